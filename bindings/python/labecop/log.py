"""set_log_handler: the library's log messages (belief depletion, failed runs) to Python."""
import logging

from . import _library as L

LEVELS = {0: logging.ERROR, 1: logging.WARNING, 2: logging.INFO, 3: logging.DEBUG}
_installed = None  # the ctypes callback must live as long as the library may call it


def set_log_handler(handler=None, max_level=1):
    """handler(level, message) receives the library's messages up to max_level (0 error,
    1 warning, 2 info, 3 debug), possibly from experiment worker threads; None removes it.
    log_to_python() sends them to the logging module's "labecop" logger instead."""
    global _installed

    def call(level, message, _payload):
        try:
            handler(level, message.decode("utf-8", "replace"))
        except BaseException:  # never into C; a broken handler loses the message
            pass
    _installed = L.LOG_FN(call) if handler else None
    L.lib.lbc_set_log_handler(_installed or L.LOG_FN(), None, max_level)


def log_to_python(max_level=1):
    logger = logging.getLogger("labecop")
    set_log_handler(lambda level, message: logger.log(LEVELS.get(level, logging.DEBUG), message),
                    max_level)
