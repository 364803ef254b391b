"""tcopt's plotting module: draws figures from the CSV/JSON files tcopt writes.

Run as ``python3 -m tcopt_plot FIGURE ARGS...`` (tcopt does this itself). Each figure kind is
a function in one of the submodules, registered with ``@figure("name")``; the submodule owns
its figures and its command-line arguments.

Several figures in one run: ``FIGURE ARGS... --next FIGURE ARGS...``. The interpreter's start
and matplotlib's import (about 0.4 s) are then paid once. A figure that fails is reported on
stderr and the others are still drawn; the exit status is 1 when any failed.
"""
import argparse
import importlib
import pkgutil
import sys

import matplotlib

matplotlib.use("Agg")

from tcopt_plot.registry import FIGURES  # noqa: E402

NEXT = "--next"  # separates the figures of one run


def main(argv):
    package = sys.modules["tcopt_plot"]
    for info in pkgutil.iter_modules(package.__path__):
        if info.name not in ("registry", "__main__"):
            importlib.import_module(f"tcopt_plot.{info.name}")
    parser = argparse.ArgumentParser(prog="tcopt_plot")
    sub = parser.add_subparsers(dest="figure", required=True)
    for name, (func, add_args, help_text) in sorted(FIGURES.items()):
        p = sub.add_parser(name, help=help_text)
        add_args(p)
        p.set_defaults(func=func)
    figures = [[]]
    for arg in argv:
        if arg == NEXT:
            figures.append([])
        else:
            figures[-1].append(arg)
    failed = 0
    for figure_argv in figures:
        try:
            args = parser.parse_args(figure_argv)
            args.func(args)
        except SystemExit as e:  # argparse's refusal, already printed
            if len(figures) == 1:
                raise
            failed += 1 if e.code else 0
        except Exception as e:  # noqa: BLE001 - one figure's failure must not stop the rest
            if len(figures) == 1:
                raise
            print(f"tcopt_plot: {' '.join(figure_argv[:1])} failed: {e}", file=sys.stderr)
            failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
