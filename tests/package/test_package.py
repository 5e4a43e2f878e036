#!/usr/bin/env python3
"""The package a user installs, installed and used outside the checkout.

1. cpack -G DEB in the build folder: the .deb's control fields (its
   dependencies from dpkg-shlibdeps) and its files; dpkg -x into a scratch
   root.
2. cmake --install --prefix into a second scratch folder (another prefix:
   the data is found relative to the program, wherever it is).
For each: from a folder outside the checkout, with ATTITUDE_DATA_DIR unset,
the installed program says its data is its own share/attitude, renders the
bundled comparison and a preset byte for byte as the build tree's program
does, and `golden run` passes on the installed example suite.
"""
import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL: " + message)
    return condition


def run(cmd, cwd=None, env=None, timeout=300):
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    return p


def clean_env():
    env = dict(os.environ)
    env.pop("ATTITUDE_DATA_DIR", None)
    return env


def use_installed(program: Path, data: Path, reference: Path, work: Path, what: str):
    env = clean_env()
    work.mkdir(parents=True, exist_ok=True)
    v = run([str(program), "--data-folder"], cwd=work, env=env)
    check(v.returncode == 0, f"{what}: --data-folder exits {v.returncode}: {v.stderr}")
    check(v.stdout == f"{data}\n", f"{what}: --data-folder should print {data}, said: {v.stdout!r}")

    for name, extra in (("comparison", []), ("gimbal-lock", ["--preset", "gimbal-lock"])):
        ours = work / f"{name}.png"
        theirs = work / f"{name}.reference.png"
        a = run([str(program), "shot", *extra, "-o", str(ours), "--backend", "vulkan"], cwd=work, env=env)
        check(a.returncode == 0, f"{what}: shot {name} exits {a.returncode}: {a.stderr}")
        b = run([str(reference), "shot", *extra, "-o", str(theirs), "--backend", "vulkan"], cwd=work, env=env)
        check(b.returncode == 0, f"build tree: shot {name} exits {b.returncode}: {b.stderr}")
        if ours.exists() and theirs.exists():
            check(ours.read_bytes() == theirs.read_bytes(),
                  f"{what}: the installed program's {name} differs from the build tree's")
            check(ours.stat().st_size > 10000, f"{what}: {name} is only {ours.stat().st_size} bytes")

    # export animates the installed aircraft: the same file as the build tree's.
    ours, theirs = work / "turn.glb", work / "turn.reference.glb"
    spec = ["export", "--from", "fixed:xyz:0,90,0", "--to", "fixed:xyz:90,45,90", "--method", "fixed"]
    e = run([str(program), *spec, "-o", str(ours)], cwd=work, env=env)
    check(e.returncode == 0, f"{what}: export exits {e.returncode}: {e.stderr}")
    f = run([str(reference), *spec, "-o", str(theirs)], cwd=work, env=env)
    check(f.returncode == 0, f"build tree: export exits {f.returncode}: {f.stderr}")
    if ours.exists() and theirs.exists():
        check(ours.read_bytes() == theirs.read_bytes(), f"{what}: the installed program's export differs")

    # The video writer is the installed module, loaded from beside the program.
    module = program.parent.parent / "lib" / "attitude" / "attitude-media.so"
    m = run([str(program), "--media-module"], cwd=work, env=env)
    check(m.returncode == 0 and m.stdout == f"{module}\n",
          f"{what}: --media-module should print {module}, said: {m.stdout!r} {m.stderr!r}")
    clip = work / "clip.gif"
    c = run([str(program), "shot", "--frames", "3", "--size", "160x90", "-o", str(clip)], cwd=work, env=env)
    check(c.returncode == 0 and clip.is_file() and clip.read_bytes()[:6] == b"GIF89a",
          f"{what}: the installed program wrote no GIF: {c.stderr}")

    suite = data / "examples" / "golden"
    check((suite / "gimbal-lock.json").is_file(), f"{what}: no example suite at {suite}")
    results = work / "golden-results"
    g = run([str(program), "golden", "run", str(suite), "--backend", "all", "--results", str(results), "--quiet"],
            cwd=work, env=env)
    check(g.returncode == 0, f"{what}: golden run on the installed suite exits {g.returncode}: {g.stdout}{g.stderr}")
    check("passed, 0 failed, 0 missing" in g.stdout, f"{what}: golden run summary: {g.stdout!r}")
    check((results / "results.json").is_file(), f"{what}: golden run wrote no results.json")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True, type=Path)
    ap.add_argument("--source", required=True, type=Path)
    args = ap.parse_args()
    reference = args.build / "attitude"
    source = args.source.resolve()

    with tempfile.TemporaryDirectory(prefix="attitude-package-") as tmp:
        tmp = Path(tmp)
        check(not str(tmp).startswith(str(source)), f"the scratch folder {tmp} is inside the checkout")

        # 1. The .deb.
        p = run(["cpack", "-G", "DEB", "--config", str(args.build / "CPackConfig.cmake"), "-B", str(tmp / "pkg")],
                cwd=tmp)
        debs = sorted((tmp / "pkg").glob("attitude_*.deb"))
        if check(p.returncode == 0 and len(debs) == 1, f"cpack made {len(debs)} .deb: {p.stdout}{p.stderr}"):
            deb = debs[0]
            fields = run(["dpkg-deb", "-f", str(deb)]).stdout
            print(fields)
            depends = next((l for l in fields.splitlines() if l.startswith("Depends:")), "")
            for lib in ("libc6", "libstdc++6", "libglfw3", "libstb0", "zlib1g"):
                check(lib in depends, f".deb Depends lacks {lib} (dpkg-shlibdeps): {depends!r}")
            check("Recommends:" in fields and "mesa-vulkan-drivers" in fields, ".deb recommends no Vulkan driver")
            listing = run(["dpkg-deb", "-c", str(deb)]).stdout
            for lib in ("libavcodec59", "libavformat59", "libavfilter8", "libswscale6"):
                check(lib in depends, f".deb Depends lacks {lib} (the video writer module's): {depends!r}")
            for path in ("./usr/bin/attitude", "./usr/lib/attitude/attitude-media.so",
                         "./usr/share/attitude/aircraft.glb",
                         "./usr/share/attitude/scenarios/gimbal-lock.json",
                         "./usr/share/attitude/examples/golden/gimbal-lock.gl.png",
                         "./usr/share/doc/attitude/README.md", "./usr/share/doc/attitude/cli.md"):
                check(path in listing, f".deb holds no {path}")
            root = tmp / "root"
            x = run(["dpkg", "-x", str(deb), str(root)])
            if check(x.returncode == 0, f"dpkg -x: {x.stderr}"):
                use_installed(root / "usr/bin/attitude", root / "usr/share/attitude", reference, tmp / "work-deb",
                              ".deb")

        # 2. cmake --install into another prefix.
        prefix = tmp / "opt" / "attitude"
        i = run(["cmake", "--install", str(args.build), "--prefix", str(prefix), "--strip"])
        if check(i.returncode == 0, f"cmake --install: {i.stdout}{i.stderr}"):
            use_installed(prefix / "bin/attitude", prefix / "share/attitude", reference, tmp / "work-prefix",
                          "cmake --install")

    if failures:
        print(f"{len(failures)} failure(s)")
        return 1
    print("the package installs and works outside the checkout")
    return 0


if __name__ == "__main__":
    sys.exit(main())
