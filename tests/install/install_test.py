#!/usr/bin/env python3
"""An install that works from another project: `cmake --install` into a
temporary prefix, which is then moved (everything must be relative), two
external consumers built against it (CMake find_package, and cc with
pkg-config) giving the same output, and the installed CLI with its shipped
experiment files.

usage: install_test.py BUILD_DIR CONSUMER_SOURCE_DIR C_COMPILER GENERATOR
"""
import os
import shutil
import subprocess
import sys
import tempfile

build_dir, consumer_src, cc, generator = sys.argv[1:5]
failures = []


def run(cmd, check=True, **kw):
    kw.setdefault("env", env)
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if check and r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} exited {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def expect(cond, what):
    if not cond:
        failures.append(what)
        print(f"FAILED: {what}", file=sys.stderr)


# Nothing of the build tree may be found by the environment.
env = {k: v for k, v in os.environ.items()
       if k not in ("LD_LIBRARY_PATH", "PKG_CONFIG_PATH", "CMAKE_PREFIX_PATH")}

with tempfile.TemporaryDirectory(prefix="labecop-install-") as tmp:
    staged = os.path.join(tmp, "staged")
    run(["cmake", "--install", build_dir, "--prefix", staged])
    prefix = os.path.join(tmp, "moved")
    os.rename(staged, prefix)
    for f in ["lib/cmake/labecop/labecopConfig.cmake",
              "lib/cmake/labecop/labecopConfigVersion.cmake", "lib/pkgconfig/labecop.pc",
              "lib/liblabecop.so.1", "include/labecop/labecop.h", "bin/labecop-cli",
              "share/labecop/scenarios/light_dark_1d.toml",
              "share/labecop/lua/examples/light_dark_1d.toml"]:
        expect(os.path.exists(os.path.join(prefix, f)), f"{f} is installed")

    # 1. CMake: find_package(labecop 0.1 REQUIRED) and labecop::labecop.
    cm_build = os.path.join(tmp, "cmake-consumer")
    run(["cmake", "-S", consumer_src, "-B", cm_build, "-G", generator,
         f"-DCMAKE_C_COMPILER={cc}", f"-DCMAKE_PREFIX_PATH={prefix}"])
    run(["cmake", "--build", cm_build])
    by_cmake = run([os.path.join(cm_build, "consumer")]).stdout

    # A request for 1.0 is refused: 0.x satisfies only 0.y requests (SameMajorVersion).
    refused = run(["cmake", "-S", consumer_src, "-B", os.path.join(tmp, "want-1.0"), "-G",
                   generator, f"-DCMAKE_C_COMPILER={cc}", f"-DCMAKE_PREFIX_PATH={prefix}",
                   "-DLABECOP_WANT=1.0"], check=False)
    expect(refused.returncode != 0 and "0.1.0" in refused.stderr,
           "find_package(labecop 1.0) fails naming the installed 0.1.0")

    # 2. pkg-config and a plain compiler; the .pc finds the prefix from its own place.
    env["PKG_CONFIG_PATH"] = os.path.join(prefix, "lib", "pkgconfig")
    flags = run(["pkg-config", "--cflags", "--libs", "labecop"]).stdout.split()
    libdir = run(["pkg-config", "--variable=libdir", "labecop"]).stdout.strip()
    expect(os.path.realpath(libdir) == os.path.realpath(os.path.join(prefix, "lib")),
           f"pkg-config libdir {libdir} is the moved prefix's lib")
    pc_exe = os.path.join(tmp, "pc-consumer")
    run([cc, "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror",
         os.path.join(consumer_src, "consumer.c"), "-o", pc_exe, *flags,
         f"-Wl,-rpath,{libdir}"])
    by_pkgconfig = run([pc_exe]).stdout
    print(by_cmake, end="")
    expect(by_cmake.startswith("labecop 0.1.0 actions: ") and len(by_cmake.split()) > 5,
           f"the CMake consumer prints its actions: {by_cmake!r}")
    expect(by_cmake == by_pkgconfig,
           f"both consumers print the same: {by_cmake!r} vs {by_pkgconfig!r}")

    # 3. The installed CLI runs (RUNPATH $ORIGIN/../lib) and checks the shipped files
    #    from another directory: paths inside them are relative to the file.
    cli = os.path.join(prefix, "bin", "labecop-cli")
    version = run([cli, "--version"]).stdout
    expect(version.startswith("labecop-cli 0.1.0 (library 0.1.0, ABI 1)"),
           f"labecop-cli --version: {version!r}")
    share = os.path.join(prefix, "share", "labecop")
    for f in ["scenarios/light_dark_1d.toml", "lua/examples/light_dark_1d.toml"]:
        r = run([cli, "check", os.path.join(share, f)], check=False, cwd=tmp)
        expect(r.returncode == 0, f"labecop-cli check {f}: {r.stdout}{r.stderr}")
    if shutil.which("readelf"):
        dyn = run(["readelf", "-d", cli]).stdout
        expect("[$ORIGIN/../lib]" in dyn, "the CLI's RUNPATH is $ORIGIN/../lib only")

    # 4. The installed Python package finds the installed library next to it
    #    (its _paths.py is relative), from the moved prefix.
    pydir = os.path.join(prefix, "lib", "python3", "dist-packages")
    if os.path.isdir(os.path.join(pydir, "labecop")):
        r = run([sys.executable, "-c",
                 "import labecop, sys; m = labecop.Model.scenario('light_dark_1d');"
                 "p = labecop.Planner(m, 'pomcp', seed=3); p.reset(100);"
                 "print(labecop.version(), p.plan(episodes=200) in range(5))"],
                check=False, cwd=tmp, env=dict(env, PYTHONPATH=pydir))
        expect(r.returncode == 0 and r.stdout.strip() == "0.1.0 True",
               f"the installed Python package: {r.stdout}{r.stderr}")
        # The figure tool is installed with the package and draws without the C library;
        # Debian's python3 is the one with python3-matplotlib (scripts/setup.sh).
        plot_python = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
        trace = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python",
                             "plot_fixtures", "passage_trace.jsonl")
        figure = os.path.join(tmp, "passage.png")
        r = run([plot_python, "-m", "labecop.plot", "run", trace, "-o", figure], check=False,
                cwd=tmp, env=dict(env, PYTHONPATH=pydir, LABECOP_LIBRARY="/nonexistent.so"))
        expect(r.returncode == 0 and os.path.exists(figure) and os.path.getsize(figure) > 10000,
               f"python3 -m labecop.plot from the installed package: {r.stdout}{r.stderr}")
    else:
        expect(False, f"no Python package under {pydir}")

sys.exit(1 if failures else 0)
