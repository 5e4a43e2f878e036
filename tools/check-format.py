#!/usr/bin/env python3
"""Every C++ source of the project is laid out by its .clang-format.

usage: tools/check-format.py [--fix] [--clang-format PATH]

Lists the C++ files git tracks under src/, tests/ and tools/ (every *.cpp,
*.hpp, *.h) and asks clang-format whether each is formatted; prints each one
that is not, with the first lines clang-format would change, and exits 1.
--fix formats them in place. Before checking the tree it shows that the
check fails on a file it has unformatted itself (a check that cannot fail
proves nothing). Standard library only; needs clang-format (Debian's
clang-format package: the version decides the layout, so CI and developers
use the same one).
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FOLDERS = ("src", "tests", "tools")
SUFFIXES = (".cpp", ".hpp", ".h")


def sources():
    try:
        listed = subprocess.run(["git", "-C", REPO, "ls-files", "--", *FOLDERS], check=True, capture_output=True,
                                text=True).stdout.split("\n")
    except (OSError, subprocess.CalledProcessError):
        # Not a git checkout (an unpacked source tarball): every file on disk.
        listed = [os.path.relpath(os.path.join(d, f), REPO) for folder in FOLDERS
                  for d, _, files in os.walk(os.path.join(REPO, folder)) for f in files]
    return sorted(p for p in listed if p.endswith(SUFFIXES) and os.path.isfile(os.path.join(REPO, p)))


def unformatted(clang_format, paths, cwd):
    """The paths clang-format would change, each with its first complaint."""
    bad = []
    # A few files a call keeps the command line short and the run quick.
    for i in range(0, len(paths), 40):
        chunk = paths[i:i + 40]
        r = subprocess.run([clang_format, "--dry-run", "--Werror", "--style=file", *chunk], cwd=cwd,
                           capture_output=True, text=True)
        if r.returncode == 0:
            continue
        for p in chunk:
            one = subprocess.run([clang_format, "--dry-run", "--Werror", "--style=file", p], cwd=cwd,
                                 capture_output=True, text=True)
            if one.returncode != 0:
                bad.append((p, "\n".join(one.stderr.splitlines()[:3])))
    return bad


def self_test(clang_format):
    """The check reports a file whose layout it has spoiled."""
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(os.path.join(REPO, ".clang-format"), tmp)
        with open(os.path.join(tmp, "spoiled.cpp"), "w") as f:
            f.write("int   main( ) {return 0;}\n")
        with open(os.path.join(tmp, "fine.cpp"), "w") as f:
            f.write("int main() {\n    return 0;\n}\n")
        found = [p for p, _ in unformatted(clang_format, ["spoiled.cpp", "fine.cpp"], tmp)]
        return found == ["spoiled.cpp"]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fix", action="store_true", help="format the files in place")
    parser.add_argument("--clang-format", default=shutil.which("clang-format") or "clang-format")
    args = parser.parse_args()
    if not shutil.which(args.clang_format):
        print(f"check-format: no {args.clang_format} (install Debian's clang-format; tools/setup.sh does)",
              file=sys.stderr)
        return 2
    paths = sources()
    if args.fix:
        for i in range(0, len(paths), 40):
            subprocess.run([args.clang_format, "-i", "--style=file", *paths[i:i + 40]], cwd=REPO, check=True)
        print(f"check-format: formatted {len(paths)} files")
        return 0
    if not self_test(args.clang_format):
        print("FAIL check-format does not report a file it spoiled", file=sys.stderr)
        return 1
    print("ok   a spoiled file is reported")
    bad = unformatted(args.clang_format, paths, REPO)
    for p, why in bad:
        print(f"FAIL {p} is not laid out by .clang-format (tools/check-format.py --fix):\n{why}")
    print(f"check-format: {len(paths) - len(bad)} of {len(paths)} files formatted")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
