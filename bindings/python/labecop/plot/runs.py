"""Figures of one run from a trace file (docs/traces.md): Passage, LightDark1D and
4DOF-Factory. The geometry drawn here mirrors the scenario code; docs/passage.md,
docs/scenarios.md §LightDark and docs/factory_4dof.md define it."""
import math

from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle

# Passage (docs/passage.md, "The model as implemented").
PASSAGE_AREA = (8.0, 6.0)
PASSAGE_GOAL_Y = 5.0
PASSAGE_OBSTACLE_HALF_WIDTH = 0.5
# 4DOF-Factory (scenarios/factory_4dof/fcl_collision.cpp, factory1 layout): (centre, size).
FACTORY_BOXES = [((-1.2, 3.4, -1.0), (0.4, 3.0, 6.0)), ((1.2, 5.0, -0.5), (0.4, 3.0, 6.0)),
                 ((1.0, 2.0, -0.5), (1.0, 1.0, 1.6)), ((1.0, 2.0, 1.5), (4.0, 0.4, 0.6)),
                 ((2.0, -1.5, 0.0), (1.6, 1.6, 1.6))]
FACTORY_GOAL, FACTORY_GOAL_RADIUS, FACTORY_LINK_LENGTH = (0.0, 4.0, 0.0), 0.3, 1.0


def _path(run, with_terminal_state=True):
    """The true states visited: each step's state, then the last step's next_state (left out
    when the run ended terminal and the model's terminal state is only a marker)."""
    last = [] if run[-1]["terminal"] and not with_terminal_state else [run[-1]["next_state"]]
    return [s["state"] for s in run] + last


def _title(run, name):
    first = run[0]
    point = f", point {first['point']}" if first["point"] else ""
    total = sum(s["reward"] for s in run)
    return f"{name}: {first['solver']} run {first['run']}{point}, {len(run)} steps, " \
           f"undiscounted reward {total:g}"


def plot_passage(run, belief_step=None):
    """The map, the true obstacles (squares), the belief's obstacle centres at one step
    (dots; by default the last step's, which has seen every scan), each SCAN's ranges
    (dashed circles about the robot), and the robot's path."""
    fig = Figure(figsize=(6.4, 5.2), layout="constrained")
    ax = fig.add_subplot()
    width, height = PASSAGE_AREA
    ax.add_patch(Rectangle((0, PASSAGE_GOAL_Y), width, height - PASSAGE_GOAL_Y, color="C2",
                           alpha=0.15, label="goal"))
    state = run[0]["state"]
    for i in range(3):
        cx, cy = state[2 + 2 * i], state[3 + 2 * i]
        h = PASSAGE_OBSTACLE_HALF_WIDTH
        ax.add_patch(Rectangle((cx - h, cy - h), 2 * h, 2 * h, facecolor=f"C{i}", alpha=0.35,
                               edgecolor=f"C{i}", label=f"obstacle {i + 1}"))
    step = run[-1] if belief_step is None else run[belief_step]
    for i in range(3):
        rows = step.get("belief") or []
        ax.scatter([r[2 + 2 * i] for r in rows], [r[3 + 2 * i] for r in rows], s=6,
                   color=f"C{i}", alpha=0.6)
    scans = [s for s in run if s["action_name"] == "SCAN"]
    for s in scans:
        x, y = s["state"][0], s["state"][1]
        for i, distance in enumerate(s["observation"]):
            ax.add_patch(Circle((x, y), distance, fill=False, edgecolor=f"C{i}",
                                linestyle="--", linewidth=0.7, alpha=0.7))
    path = _path(run)
    ax.plot([p[0] for p in path], [p[1] for p in path], color="black", marker=".",
            label="robot path")
    ax.scatter([s["state"][0] for s in scans], [s["state"][1] for s in scans], marker="*",
               s=120, color="gold", edgecolor="black", zorder=3, label=f"SCAN ({len(scans)})")
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.set_aspect("equal")
    ax.set_xlabel(f"x (dots: belief at step {step['t']}; dashed: scan ranges)")
    ax.set_ylabel("y")
    ax.set_title(_title(run, "Passage"), fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    return fig


def plot_light_dark(run, light=10.0):
    """Position over time: the true state (line), the belief sample at each step (dots), the
    light (where the observation noise is smallest) and the goal s = 0."""
    fig = Figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.add_subplot()
    belief_t = [s["t"] for s in run for _ in (s.get("belief") or [])]
    belief_x = [row[0] for s in run for row in (s.get("belief") or [])]
    ax.scatter(belief_t, belief_x, s=5, color="C0", alpha=0.35, label="belief sample")
    path = _path(run, with_terminal_state=False)  # the absorbing state ⊥ is stored as 61
    ax.plot(range(len(path)), [p[0] for p in path], color="black", marker="o", markersize=3,
            label="true position")
    ax.axhline(light, color="gold", linewidth=3, alpha=0.8, label=f"light (s = {light:g})")
    ax.axhline(0.0, color="C2", linestyle="--", label="goal (declare at s = 0)")
    ax.set_xlabel("step")
    ax.set_ylabel("position s")
    ax.set_title(_title(run, "LightDark1D"), fontsize=9)
    ax.legend(fontsize=7)
    return fig


def _matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def _rot(axis, angle):
    c, s = math.cos(angle), math.sin(angle)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]] if axis == "z" else [[c, 0, s], [0, 1, 0], [-s, 0, c]]


def factory_joint_positions(q):
    """The joint origins and the tip of the arm at joint angles q (docs/factory_4dof.md:
    T1 = Rz(q1), T2 = T1·Tx(1)·Ry(q2), T3 = T2·Tx(1)·Ry(q3), T4 = T3·Tx(1)·Rz(q4))."""
    rotation, origin = _rot("z", q[0]), [0.0, 0.0, 0.0]
    points = [tuple(origin)]
    for joint in range(1, 5):
        origin = [origin[i] + rotation[i][0] * FACTORY_LINK_LENGTH for i in range(3)]
        points.append(tuple(origin))
        if joint < 4:
            rotation = _matmul(rotation, _rot("z" if joint == 3 else "y", q[joint]))
    return points


def plot_factory(run):
    """The end-effector (tip) path from above (x, y) and from the side (x, z), with the
    boxes of the factory1 layout, the goal sphere and the arm at the start and the end."""
    fig = Figure(figsize=(9.0, 4.4), layout="constrained")
    top, side = fig.subplots(1, 2)
    path = _path(run)
    tips = [factory_joint_positions(state[:4])[-1] for state in path]
    for ax, (a, b), name in ((top, (0, 1), "y"), (side, (0, 2), "z")):
        for centre, size in FACTORY_BOXES:
            ax.add_patch(Rectangle((centre[a] - size[a] / 2, centre[b] - size[b] / 2), size[a],
                                   size[b], color="grey", alpha=0.35))
        ax.add_patch(Circle((FACTORY_GOAL[a], FACTORY_GOAL[b]), FACTORY_GOAL_RADIUS, color="C2",
                            alpha=0.4, label="goal"))
        for state, style, label in ((path[0], ":", "arm at start"), (path[-1], "-", "arm at end")):
            joints = factory_joint_positions(state[:4])
            ax.plot([p[a] for p in joints], [p[b] for p in joints], color="C1",
                    linestyle=style, linewidth=2, label=label)
        ax.plot([t[a] for t in tips], [t[b] for t in tips], color="black", marker=".",
                label="tip path")
        ax.set_xlim(-2.5, 4.5)
        ax.set_ylim(-2.5 if b == 1 else -1.0, 5.5 if b == 1 else 3.0)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel(f"{name} [m]")
    top.set_title("from above", fontsize=9)
    side.set_title("from the side", fontsize=9)
    side.legend(fontsize=7, loc="upper right")
    fig.suptitle(_title(run, "4DOF-Factory"), fontsize=9)
    return fig


def plot_run(model, run, belief_step=None, light=10.0):
    """The figure for the trace's model."""
    if model == "passage":
        return plot_passage(run, belief_step)
    if model == "light_dark_1d":
        return plot_light_dark(run, light)
    if model == "factory_4dof":
        return plot_factory(run)
    raise ValueError(f"no run figure for model {model!r}; there are figures for passage, "
                     "light_dark_1d and factory_4dof")
