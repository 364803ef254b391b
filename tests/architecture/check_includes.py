#!/usr/bin/env python3
"""Reads every #include of the project's C++ sources and fails on one that runs against the
documented direction of dependencies (README, "Layout"; docs/architecture.md):

    cli -> coordinator / report -> run -> client -> optimise -> evaluation -> proto -> common
    worker -> evaluation; coordinator, worker, client -> transport -> proto
    optimise (and so coordinator, client), run, report, cli -> alignment -> common

common/ includes no networking; the optimisers include neither the coordinator nor the
client; nothing but cli/ (and the tests) includes the report.

Usage: check_includes.py SOURCE_DIR. Prints every violation; exit 1 if there is one.
"""
import pathlib
import re
import sys

# Each room and the rooms its files may include (itself always). The order is the layering:
# a room may include only rooms below it.
ALLOWED = {
    "common": set(),
    "alignment": {"common"},
    "proto": {"common"},
    "transport": {"proto", "common"},
    "evaluation": {"proto", "common"},
    "worker": {"evaluation", "transport", "proto", "common"},
    "optimise": {"alignment", "evaluation", "proto", "common"},
    "coordinator": {"alignment", "optimise", "evaluation", "transport", "proto", "common"},
    "client": {"alignment", "optimise", "evaluation", "transport", "proto", "common"},
    "run": {"alignment", "client", "optimise", "evaluation", "transport", "proto", "common"},
    "report": {"alignment", "run", "client", "optimise", "evaluation", "transport", "proto", "common"},
    "cli": {"alignment", "coordinator", "report", "run", "client", "optimise", "evaluation", "worker",
            "transport", "proto", "common"},
    "fuzz": {"proto", "common"},
}
# Folders whose files may include any room: they test or measure the rooms.
UNRESTRICTED = {"tests", "bench"}

# System headers of networking, which common/ (the physics) must never include.
NETWORKING = re.compile(
    r"^(zmq\.h|zmq\.hpp|zmq_addon\.hpp|httplib\.h|sqlite3\.h|sodium\.h|sys/socket\.h|"
    r"netinet/.*|arpa/.*|netdb\.h)$")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def violations(source_dir):
    found = []
    rooms = set(ALLOWED) | UNRESTRICTED
    for path in sorted(source_dir.rglob("*")):
        if path.suffix not in {".h", ".hpp", ".cc", ".cpp"} or not path.is_file():
            continue
        relative = path.relative_to(source_dir)
        room = relative.parts[0]
        if room not in rooms or "build" in relative.parts[:1]:
            continue
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            quote, header = match.groups()
            where = f"{relative}:{number}: includes {header}"
            if quote == "<":
                if room == "common" and NETWORKING.match(header):
                    found.append(f"{where}: common/ includes no networking")
                continue
            target = header.split("/")[0]
            if target not in rooms or target == room or room in UNRESTRICTED:
                continue
            if target in UNRESTRICTED:
                found.append(f"{where}: {target}/ is not a library")
            elif target not in ALLOWED[room]:
                found.append(f"{where}: {room}/ may include only "
                             f"{', '.join(sorted(ALLOWED[room])) or 'itself'}")
    return found


def main():
    source_dir = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    if not (source_dir / "common").is_dir():
        print(f"check_includes: {source_dir} has no common/: not the source tree", file=sys.stderr)
        return 2
    found = violations(source_dir)
    for v in found:
        print(v)
    print(f"check_includes: {len(found)} include(s) against the layering")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
