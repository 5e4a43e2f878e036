"""attitude golden end to end (label golden). One check per invocation:

  must-fail      deliberately wrong renders (--variant) of a sample of goldens fail
  deterministic  blessing twice gives byte-identical PNGs, and another
                 LP_NUM_THREADS passes against the committed goldens
  report         a failing run's index.html references files that exist, and
                 headless Chromium shows it (a screenshot that is not blank)
  cli            exit statuses, the summary line, results.json, missing goldens,
                 both backends in worker processes, no device, scenario files
                 that are not usable, JUnit, driver warnings on a pass
  interrupt      SIGTERM and SIGKILL in the middle of a run: a report of what
                 ran, and a results folder the next run takes
  folders        scenarios in subfolders (results and bless --from in the same
                 subfolders, orphans found there), hidden and results folders
                 ignored, golden sets of other drivers (drivers/SET/) chosen by
                 the renderer their records name
  shards         --shard K/N runs of the suite merge (golden merge) to the
                 verdict of one run, a failure in one shard fails the merge,
                 a missing or repeated shard is named; --jobs N inside a
                 backend gives the images of --jobs 1
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pngs  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

# scenario -> the variants that must fail on it. Left out on purpose (docs/golden.md):
# t-off-0.02 on identical-keys and light-changed on textured-model change
# (almost) nothing they could show.
MUST_FAIL = {
    "key-off-half-degree": ["gimbal-lock", "one-sample-no-lines", "matrix-nonsense", "sequence-loop"],
    "methods-swapped": ["aircraft-placement", "antipodal-quat-short", "all-methods", "euler-wobble"],
    "t-off-0.02": ["gimbal-lock", "up-vector-flip", "keys-180-apart", "hemisphere-flip"],
    "key-times-shifted": ["sequence-loop", "euler-wobble", "hemisphere-flip"],
    "fov-off-1-degree": ["matrix-lerp-singular", "textured-model", "filmstrip"],
    "light-changed": ["aircraft-placement", "degenerate-up", "matrix-nonsense"],
    "culling-reversed": ["identical-keys", "transparent-background", "textured-model"],
    "label-colour-changed": ["gimbal-lock", "transparent-background", "sequence-loop", "round-off"],
    "label-size-plus-one": ["gimbal-lock", "one-sample-no-lines", "hemisphere-flip", "all-methods"],
    "line-width-plus-one": ["gimbal-lock", "sequence-loop", "round-off", "up-vector-flip"],
}


def run(attitude, *args, env=None, check_status=None):
    e = dict(os.environ)
    e.update(env or {})
    p = subprocess.run([attitude, *args], capture_output=True, text=True, env=e, timeout=300)
    if check_status is not None and p.returncode != check_status:
        raise AssertionError(f"{' '.join(args)}: exit {p.returncode}, expected {check_status}\n"
                             f"stdout:\n{p.stdout}\nstderr:\n{p.stderr}")
    return p


def results(folder):
    return json.load(open(os.path.join(folder, "results.json")))


def must_fail(a, tmp, backend):
    for variant, names in MUST_FAIL.items():
        out = os.path.join(tmp, variant)
        only = [x for n in names for x in ("--only", n)]
        run(a.attitude, "golden", "run", HERE, "--backend", backend, "--variant", variant, "--results", out,
            "--quiet", *only, check_status=1)
        r = results(out)
        for image in r["images"]:
            assert image["status"] == "failed", f"{variant} on {image['scenario']}: {image['status']}: {image['message']}"
            assert image["files"]["actual"] and image["files"]["diff"], image
            print(f"{variant:22s} {image['scenario']:24s} {image['frame']}: {image['message']}")
        assert len(r["images"]) >= len(names)


def deterministic(a, tmp):
    # Bless a sample twice into copies of the folder: the PNGs must be byte-identical.
    sample = ["gimbal-lock", "transparent-background", "one-sample-no-lines"]
    copies = []
    for k in range(2):
        d = os.path.join(tmp, f"bless{k}")
        os.makedirs(d)
        for n in sample:
            shutil.copy(os.path.join(HERE, n + ".json"), d)
        run(a.attitude, "golden", "bless", d, "--quiet", check_status=0)
        copies.append(d)
    for f in sorted(os.listdir(copies[0])):
        if f.endswith(".png"):
            same = open(os.path.join(copies[0], f), "rb").read() == open(os.path.join(copies[1], f), "rb").read()
            assert same, f"{f}: two renders on this machine differ"
            print(f"byte-identical: {f}")
    # The committed goldens under other rasteriser thread counts.
    for threads in ("1", "3"):
        out = os.path.join(tmp, "threads" + threads)
        p = run(a.attitude, "golden", "run", HERE, "--results", out, "--quiet", *[x for n in sample for x in ("--only", n)],
                env={"LP_NUM_THREADS": threads}, check_status=0)
        print(f"LP_NUM_THREADS={threads}: {p.stdout.strip()}")
        assert all(i["comparison"]["max_channel_difference"] == 0 for i in results(out)["images"])


def report(a, tmp):
    out = os.path.join(tmp, "report")
    run(a.attitude, "golden", "run", HERE, "--backend", "gl", "--variant", "key-off-half-degree", "--results", out,
        "--only", "gimbal-lock", "--only", "aircraft-placement", "--quiet", check_status=1)
    html = open(os.path.join(out, "index.html")).read()
    refs = re.findall(r'src="([^"]+)"', html)
    assert refs, "the report shows no images"
    for ref in refs:
        assert os.path.isfile(os.path.join(out, ref)), f"index.html references {ref}, which is not there"
    assert "failed" in html and "hover" in html.lower()
    # Every image opens alone (a link to itself), and a box shows them all at 1:1.
    hrefs = re.findall(r'href="([^"]+)"', html)
    assert set(refs) <= set(hrefs), set(refs) - set(hrefs)
    assert 'id="one-to-one"' in html and "#one-to-one:checked ~ main img { max-width: none; }" in html
    # With --keep-passing the passing images are written and shown.
    kept = os.path.join(tmp, "kept")
    run(a.attitude, "golden", "run", HERE, "--backend", "gl", "--results", kept, "--only", "gimbal-lock",
        "--only", "identical-keys", "--keep-passing", "--quiet", check_status=0)
    kept_html = open(os.path.join(kept, "index.html")).read()
    for name in ("gimbal-lock.gl.actual.png", "identical-keys.gl.actual.png"):
        assert os.path.isfile(os.path.join(kept, name)), name
        assert f'src="{name}"' in kept_html, f"--keep-passing wrote {name} but the report does not show it"
    shot = a.screenshot or os.path.join(tmp, "report.png")
    p = subprocess.run([a.chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                        f"--screenshot={shot}", "--window-size=1400,900", "file://" + os.path.join(out, "index.html")],
                       capture_output=True, text=True, timeout=120)
    assert os.path.isfile(shot), f"no screenshot: {p.stderr[-2000:]}"
    w, h, rows = pngs.read_png(shot)
    colours = set()
    for y in range(0, h, 7):
        row = rows[y]
        for x in range(0, w, 7):
            colours.add(row[4 * x:4 * x + 3])
    print(f"screenshot {shot}: {w}x{h}, {len(colours)} distinct colours in a 1/49 sample")
    assert len(colours) > 50, "the screenshot of the report looks blank"
    # The 4:1 box, ticked: the failures' images fill far more of the window,
    # with their pixels as squares (so fewer distinct colours per area).
    assert 'id="zoom-4"' in html and "zoom: 4; image-rendering: pixelated;" in html
    zoomed_html = os.path.join(out, "zoomed.html")
    open(zoomed_html, "w").write(html.replace('id="zoom-4">', 'id="zoom-4" checked>'))
    zoomed_shot = os.path.join(tmp, "zoomed.png")
    subprocess.run([a.chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                    f"--screenshot={zoomed_shot}", "--window-size=1400,900", "file://" + zoomed_html],
                   capture_output=True, text=True, timeout=120)

    def scene_background(path):  # the renders' own background, #20242a: how much of the window they fill
        w, h, rows = pngs.read_png(path)
        hits = sum(1 for y in range(0, h, 5) for x in range(0, w, 5) if rows[y][4 * x:4 * x + 3] == b"\x20\x24\x2a")
        return hits / ((h // 5 + 1) * (w // 5 + 1))
    plain_fill, zoomed_fill = scene_background(shot), scene_background(zoomed_shot)
    print(f"the renders fill {plain_fill:.2f} of the window, {zoomed_fill:.2f} with the 4:1 box ticked")
    assert zoomed_fill > plain_fill + 0.2, (plain_fill, zoomed_fill)


def cli(a, tmp):
    # Bad input: exit 2 with a message naming the culprit.
    for args, words in [
        (["golden", "run", os.path.join(tmp, "nowhere")], "nowhere"),
        (["golden", "run", HERE, "--only", "no-such-scenario"], "no-such-scenario"),
        (["golden", "run", HERE, "--backend", "metal"], "--backend"),
        (["golden", "run", HERE, "--variant", "nonsense"], "--variant"),
        (["golden", "run", HERE, "--jobs", "-1"], "--jobs"),
        (["golden", "run", HERE, "--jobs", "0"], "--jobs 0"),
        (["golden", "run", HERE, "--junit", tmp], "--junit"),
        (["golden"], ""),
    ]:
        p = run(a.attitude, *args, check_status=2)
        assert words in p.stderr, (args, p.stderr)
    # Scenario files that are not usable (one that does not parse, a stray
    # notes.json) are error rows; the others still run; exit 2; the report is
    # written all the same.
    bad = os.path.join(tmp, "bad")
    os.makedirs(bad)
    open(os.path.join(bad, "broken.json"), "w").write('{"keys": {"from": "fixed:xyz:0,0,0"}, "image": {"width": 3}}')
    open(os.path.join(bad, "notes.json"), "w").write('{"todo": "bless the new ones"}')
    for f in os.listdir(HERE):
        if f.startswith("identical-keys."):
            shutil.copy(os.path.join(HERE, f), bad)
    bad_results = os.path.join(tmp, "bad-results")
    bad_junit = os.path.join(tmp, "bad.xml")
    p = run(a.attitude, "golden", "run", bad, "--results", bad_results, "--junit", bad_junit, check_status=2)
    assert "broken.json" in p.stdout and "$." in p.stdout and "notes.json" in p.stdout, p.stdout
    assert "not usable" in p.stderr, p.stderr
    r = results(bad_results)
    assert r["exit_status"] == 2 and r["finished"] and r["bad_scenarios"] == 4 and r["passed"] == 2, r
    rows = {(i["scenario"], i["backend"]): i for i in r["images"]}
    for name in ("broken", "notes"):
        for backend in ("gl", "vulkan"):
            row = rows[(name, backend)]
            assert row["status"] == "error" and row["bad_scenario"] and name + ".json" in row["message"], row
    assert rows[("identical-keys", "gl")]["status"] == "passed"
    assert os.path.isfile(os.path.join(bad_results, "index.html"))
    errors = [c for c in ET.parse(bad_junit).getroot().iter("testcase") if c.find("error") is not None]
    assert sorted(c.get("name") for c in errors) == ["broken", "broken", "notes", "notes"], [c.get("name") for c in errors]
    assert all(c.find("error").get("type") == "scenario" for c in errors)
    # A folder that is not a results folder is left alone.
    mine = os.path.join(tmp, "mine")
    os.makedirs(mine)
    open(os.path.join(mine, "notes.txt"), "w").write("keep")
    p = run(a.attitude, "golden", "run", HERE, "--only", "identical-keys", "--results", mine, check_status=2)
    assert "results.json" in p.stderr and os.path.isfile(os.path.join(mine, "notes.txt"))

    # A scenario without goldens: missing, exit 1, the actual image kept for a look.
    fresh = os.path.join(tmp, "fresh")
    os.makedirs(fresh)
    shutil.copy(os.path.join(HERE, "identical-keys.json"), fresh)
    out = os.path.join(tmp, "fresh-results")
    p = run(a.attitude, "golden", "run", fresh, "--results", out, check_status=1)
    line = p.stdout.strip().splitlines()[-1]
    assert re.fullmatch(r"golden: 0 passed, 0 failed, 2 missing \(gl 0/1, vulkan 0/1\) in \d+\.\d s; report: .*index\.html",
                        line), line
    r = results(out)
    assert r["missing"] == 2 and r["exit_status"] == 1
    assert all(os.path.isfile(os.path.join(out, i["files"]["actual"])) for i in r["images"])
    # Bless (both backends, each in its own worker process), then it passes.
    p = run(a.attitude, "golden", "bless", fresh, check_status=0)
    assert "identical-keys.gl.png" in p.stdout and "identical-keys.vulkan.png" in p.stdout, p.stdout
    for f in ("identical-keys.gl.png", "identical-keys.vulkan.png", "identical-keys.gl.driver.json",
              "identical-keys.vulkan.driver.json"):
        assert os.path.isfile(os.path.join(fresh, f)), f
    record = json.load(open(os.path.join(fresh, "identical-keys.gl.driver.json")))
    assert record["driver"]["renderer"] and record["driver"]["version"], record
    p = run(a.attitude, "golden", "run", fresh, "--results", out, check_status=0)
    assert "2 passed, 0 failed, 0 missing (gl 1/1, vulkan 1/1)" in p.stdout, p.stdout
    assert "no scenario accounts for" not in p.stdout, p.stdout
    # Golden files no scenario accounts for: a deleted scenario's, a frame
    # number on a single image. Reported always; --strict fails on them.
    shutil.copy(os.path.join(fresh, "identical-keys.gl.png"), os.path.join(fresh, "gone.gl.png"))
    shutil.copy(os.path.join(fresh, "identical-keys.gl.driver.json"), os.path.join(fresh, "gone.gl.driver.json"))
    shutil.copy(os.path.join(fresh, "identical-keys.gl.png"), os.path.join(fresh, "identical-keys-0003.gl.png"))
    orphans = sorted(os.path.join(fresh, f) for f in ("gone.gl.png", "gone.gl.driver.json", "identical-keys-0003.gl.png"))
    p = run(a.attitude, "golden", "run", fresh, "--results", out, check_status=0)
    assert "golden: warning: 3 golden file(s) that no scenario accounts for" in p.stdout, p.stdout
    assert results(out)["orphans"] == orphans, results(out)["orphans"]
    strict_junit = os.path.join(tmp, "strict.xml")
    p = run(a.attitude, "golden", "run", fresh, "--results", out, "--strict", "--junit", strict_junit, check_status=1)
    assert all(o in p.stderr for o in orphans), p.stderr
    failure = ET.parse(strict_junit).getroot().find(".//testcase[@name='orphaned goldens']/failure")
    assert failure is not None and all(o in failure.text for o in orphans), ET.tostring(ET.parse(strict_junit).getroot())
    assert "no scenario accounts for" in open(os.path.join(out, "index.html")).read()
    # With --only the other scenarios' files are not judged.
    run(a.attitude, "golden", "run", fresh, "--results", out, "--strict", "--only", "identical-keys", check_status=0)
    for f in orphans:
        os.remove(f)
    # One process and one at a time give the same.
    run(a.attitude, "golden", "run", fresh, "--results", out, "--jobs", "1", check_status=0)
    # A changed driver record: a pass says so (summary, results.json, JUnit),
    # and a failure names it in its message.
    rec_path = os.path.join(fresh, "identical-keys.gl.driver.json")
    record["driver"]["version"] = "4.5 (Core Profile) Mesa 1.0.0"
    record["driver"]["mesa"] = "1.0.0"
    json.dump(record, open(rec_path, "w"))
    junit = os.path.join(tmp, "fresh.xml")
    p = run(a.attitude, "golden", "run", fresh, "--results", out, "--backend", "gl", "--junit", junit, check_status=0)
    assert "warning: 1 image blessed with another driver" in p.stdout, p.stdout
    assert results(out)["driver_changed"] == 1
    case = next(ET.parse(junit).getroot().iter("testcase"))
    assert case.find("failure") is None and "driver changed" in case.find("system-out").text, ET.tostring(case)
    p = run(a.attitude, "golden", "run", fresh, "--results", out, "--backend", "gl", "--variant", "fov-off-1-degree",
            "--junit", junit, check_status=1)
    blessed_with = "Mesa 1.0.0, " + record["driver"]["context"] + " -> "
    assert "driver changed since the golden was blessed" in p.stdout and blessed_with in p.stdout, p.stdout
    # JUnit of a failure: its figures, the bless command, the images attached.
    root = ET.parse(junit).getroot()
    assert root.get("tests") == "1" and root.get("failures") == "1", ET.tostring(root)
    case = next(root.iter("testcase"))
    assert case.get("classname") == "golden.gl" and case.get("name") == "identical-keys", case.attrib
    assert float(case.get("time")) > 0, case.attrib
    failure = case.find("failure")
    assert "SSIM" in failure.get("message") and "attitude golden bless" in failure.text, failure.text
    attached = re.findall(r"\[\[ATTACHMENT\|([^\]]+)\]\]", case.find("system-out").text)
    assert len(attached) == 3 and all(os.path.isfile(f) for f in attached), attached
    # Per-image seconds in results.json.
    assert all(i["seconds"] > 0 for i in results(out)["images"]), results(out)["images"]
    # bless --from: the run's actual image becomes the golden byte for byte
    # (nothing renders), with the run's device as its record; the same
    # variant then passes, and an ordinary bless puts things back.
    actual = os.path.join(out, results(out)["images"][0]["files"]["actual"])
    p = run(a.attitude, "golden", "bless", fresh, "--from", out, check_status=0)
    assert "1 files written" not in p.stdout and "2 files written" in p.stdout, p.stdout  # the golden and its record
    assert open(os.path.join(fresh, "identical-keys.gl.png"), "rb").read() == open(actual, "rb").read()
    assert "(from " in json.load(open(rec_path))["blessed_by"]
    run(a.attitude, "golden", "run", fresh, "--results", out, "--backend", "gl", "--variant", "fov-off-1-degree",
        check_status=0)
    # A second accepted render (NAME.BACKEND.2.png): the image passes when it
    # matches the golden or that one, and the message says which; it is no orphan.
    second = os.path.join(fresh, "identical-keys.gl.2.png")
    shutil.copy(os.path.join(fresh, "identical-keys.gl.png"), second)  # the variant's, blessed --from above
    run(a.attitude, "golden", "bless", fresh, "--backend", "gl", "--only", "identical-keys", check_status=0)
    p = run(a.attitude, "golden", "run", fresh, "--results", out, "--backend", "gl", "--variant", "fov-off-1-degree",
            "--strict", check_status=0)
    assert "against accepted render 2, identical-keys.gl.2.png" in p.stdout, p.stdout
    run(a.attitude, "golden", "run", fresh, "--results", out, "--backend", "gl", "--strict", check_status=0)
    os.remove(second)
    run(a.attitude, "golden", "run", fresh, "--results", out, "--backend", "gl", "--variant", "fov-off-1-degree",
        check_status=1)
    p = run(a.attitude, "golden", "bless", fresh, "--from", os.path.join(tmp, "nowhere"), check_status=2)
    assert "--from" in p.stderr and "results.json" in p.stderr, p.stderr
    run(a.attitude, "golden", "bless", fresh, "--backend", "gl", "--only", "identical-keys", check_status=0)
    run(a.attitude, "golden", "run", fresh, "--results", out, "--backend", "gl", check_status=0)
    # Blessed and run through another context: the record names both.
    run(a.attitude, "golden", "bless", fresh, "--backend", "gl", "--only", "identical-keys", "--gl-context", "egl",
        check_status=0)
    assert json.load(open(rec_path))["driver"]["context"] == "EGL surfaceless"
    p = run(a.attitude, "golden", "run", fresh, "--results", out, "--backend", "gl", "--gl-context", "osmesa",
            "--variant", "fov-off-1-degree", check_status=1)
    assert re.search(r"driver changed since the golden was blessed: [^\n]*EGL surfaceless -> [^\n]*OSMesa", p.stdout), p.stdout
    p = run(a.attitude, "golden", "run", fresh, "--results", out, "--gl-context", "wgl", check_status=2)
    assert "--gl-context 'wgl'" in p.stderr, p.stderr
    # A size mismatch fails with both sizes named.
    s = json.load(open(os.path.join(fresh, "identical-keys.json")))
    s["image"]["width"] = 320
    json.dump(s, open(os.path.join(fresh, "identical-keys.json"), "w"))
    p = run(a.attitude, "golden", "run", fresh, "--results", out, "--backend", "gl", check_status=1)
    assert "640x360" in p.stdout and "320x360" in p.stdout, p.stdout
    # No device: exit 1 with the device's message, and bless writes nothing.
    if a.fake_gl_dir:
        env = {"LD_LIBRARY_PATH": a.fake_gl_dir}
        p = run(a.attitude, "golden", "run", fresh, "--results", out, "--backend", "gl", env=env, check_status=1)
        assert "gl:" in p.stderr and "no device" in p.stdout, (p.stdout, p.stderr)
        before = sorted(os.listdir(fresh))
        shutil.copy(os.path.join(HERE, "keys-180-apart.json"), fresh)
        p = run(a.attitude, "golden", "bless", fresh, "--backend", "gl", "--only", "keys-180-apart", env=env,
                check_status=1)
        assert not any(f.startswith("keys-180-apart.") and f.endswith(".png") for f in os.listdir(fresh)), os.listdir(fresh)
        assert sorted(os.listdir(fresh)) == sorted(before + ["keys-180-apart.json"])
    print("cli: ok")


def interrupt(a, tmp):
    # A suite that takes a few seconds: 40 copies of a sequence scenario, no
    # goldens (each image is 'missing', its progress line printed).
    suite = os.path.join(tmp, "slow")
    os.makedirs(suite)
    s = json.load(open(os.path.join(HERE, "identical-keys.json")))
    s["image"] = {"width": 960, "height": 540}
    for i in range(40):
        json.dump(s, open(os.path.join(suite, f"case-{i:02d}.json"), "w"))
    out = os.path.join(tmp, "slow-results")
    junit = os.path.join(tmp, "slow.xml")

    def start():
        return subprocess.Popen([a.attitude, "golden", "run", suite, "--results", out, "--junit", junit],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)

    def wait_for_progress(p):
        line = p.stdout.readline()
        assert line.startswith("["), line
        # The stub is there once anything has run.
        r = results(out)
        assert r["finished"] is False and r["exit_status"] is None, r

    # SIGTERM to the parent alone: it passes it on, and reports what ran.
    p = start()
    wait_for_progress(p)
    p.send_signal(signal.SIGTERM)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 128 + signal.SIGTERM, (p.returncode, stdout, stderr)
    assert "interrupted by SIGTERM" in stderr, stderr
    r = results(out)
    assert r["finished"] and r["interrupted"] == "SIGTERM" and r["exit_status"] == 143, r
    assert r["not_run"] > 0 and r["missing"] > 0 and r["missing"] + r["not_run"] == 80, r
    assert "not run" in r["summary"], r["summary"]
    root = ET.parse(junit).getroot()
    assert int(root.get("skipped")) == r["not_run"], root.attrib

    # SIGKILL, parent and workers: the stub written first stays, says the run
    # did not finish, its JUnit fails, and the next run takes the folder.
    p = start()
    wait_for_progress(p)
    os.killpg(p.pid, signal.SIGKILL)
    p.communicate(timeout=60)
    r = results(out)
    assert r["finished"] is False, r
    assert ET.parse(junit).getroot().find(".//error") is not None
    assert "not finished" in open(os.path.join(out, "index.html")).read()
    q = run(a.attitude, "golden", "run", suite, "--results", out, "--junit", junit, "--quiet", check_status=1)
    r = results(out)
    assert r["finished"] and r["missing"] == 80 and r["not_run"] == 0, (r, q.stdout, q.stderr)
    print("interrupt: ok")


def image_rows(r):
    return sorted((i["scenario"], i["backend"], i["frame"], i["status"]) for i in r["images"])


def shards(a, tmp):
    one = os.path.join(tmp, "one")
    run(a.attitude, "golden", "run", HERE, "--results", one, "--quiet", "--jobs", "1", check_status=0)
    whole = results(one)
    # Three shards: every scenario in exactly one, each shard a proper part.
    parts = []
    seen = []
    cases = len([f for f in os.listdir(HERE) if f.endswith(".json") and not f.endswith(".driver.json")])
    for k in (1, 2, 3):
        out = os.path.join(tmp, f"shard{k}")
        p = run(a.attitude, "golden", "run", HERE, "--results", out, "--quiet", "--shard", f"{k}/3", check_status=0)
        assert f"shard {k}/3:" in p.stdout, p.stdout
        r = results(out)
        assert r["shard"]["index"] == k and r["shard"]["count"] == 3 and r["shard"]["all_cases"] == cases, r["shard"]
        names = sorted({i["scenario"] for i in r["images"]})
        assert 0 < len(names) < cases and len(names) == r["shard"]["cases"], names
        seen += names
        parts.append(out)
    assert sorted(seen) == sorted({i["scenario"] for i in whole["images"]}), seen
    # The same split on a second run (another machine of a CI matrix).
    again = os.path.join(tmp, "again")
    run(a.attitude, "golden", "run", HERE, "--results", again, "--quiet", "--shard", "2/3", check_status=0)
    assert image_rows(results(again)) == image_rows(results(parts[1]))
    merged = os.path.join(tmp, "merged")
    junit = os.path.join(tmp, "merged.xml")
    p = run(a.attitude, "golden", "merge", *parts, "--results", merged, "--junit", junit, check_status=0)
    assert f"{len(whole['images'])} passed" in p.stdout and "merged from 3" in p.stdout, p.stdout
    m = results(merged)
    assert image_rows(m) == image_rows(whole) and m["exit_status"] == 0 and m["problems"] == [], m["problems"]
    assert len(m["merged_from"]) == 3 and os.path.isfile(os.path.join(merged, "index.html"))
    assert ET.parse(junit).getroot().get("tests") == str(len(whole["images"]))

    # A failure in one shard fails the merge, with its images copied over.
    bad = os.path.join(tmp, "bad-shard")
    run(a.attitude, "golden", "run", HERE, "--results", bad, "--quiet", "--shard", "1/3", "--variant",
        "light-changed", check_status=1)
    failing = os.path.join(tmp, "merged-failing")
    run(a.attitude, "golden", "merge", bad, parts[1], parts[2], "--results", failing, check_status=1)
    f = results(failing)
    assert f["failed"] > 0 and f["exit_status"] == 1, f["summary"]
    for i in f["images"]:
        if i["status"] == "failed":
            assert os.path.isfile(os.path.join(failing, i["files"]["actual"])), i
            assert os.path.isfile(os.path.join(failing, i["files"]["diff"])), i
    # A shard missing: named, exit 1, and a JUnit failure that says so.
    partial = os.path.join(tmp, "partial")
    partial_junit = os.path.join(tmp, "partial.xml")
    p = run(a.attitude, "golden", "merge", parts[0], parts[2], "--results", partial, "--junit", partial_junit,
            check_status=1)
    assert "shard 2/3: no results given" in p.stderr, p.stderr
    assert any(c.find("failure") is not None and "shard 2/3" in c.find("failure").get("message")
               for c in ET.parse(partial_junit).getroot().iter("testcase"))
    # Bad input: the same shard twice, shards of different splits, an output
    # that is an input, a folder that holds no results.
    other = os.path.join(tmp, "other-split")
    run(a.attitude, "golden", "run", HERE, "--results", other, "--quiet", "--shard", "1/2", check_status=0)
    for args, words in [
        ([parts[0], parts[0], "--results", os.path.join(tmp, "m1")], "both shard 1/3"),
        ([parts[0], other, "--results", os.path.join(tmp, "m2")], "one of 3"),
        ([parts[0], parts[1], "--results", parts[1]], "is one of the folders to join"),
        ([parts[0], tmp, "--results", os.path.join(tmp, "m3")], "no results.json"),
        ([one, parts[0], "--results", os.path.join(tmp, "m4")], "is a shard and"),
    ]:
        p = run(a.attitude, "golden", "merge", *args, check_status=2)
        assert words in p.stderr, (args, p.stderr)
    for value, words in [("0/3", "K must be in 1..3"), ("4/3", "K must be in 1..3"), ("1/0", "N must be"),
                         ("x", "expected K/N"), ("1/2/3", "expected K/N with whole numbers")]:
        p = run(a.attitude, "golden", "run", HERE, "--results", os.path.join(tmp, "never"), "--shard", value,
                check_status=2)
        assert f"--shard {value}: {words}" in p.stderr, (value, p.stderr)

    # --jobs 3 on one backend: its cases split among three workers, the same
    # images and verdicts as one process.
    for jobs in ("1", "3"):
        out = os.path.join(tmp, f"jobs{jobs}")
        run(a.attitude, "golden", "run", HERE, "--results", out, "--quiet", "--backend", "vulkan", "--jobs", jobs,
            check_status=0)
    assert image_rows(results(os.path.join(tmp, "jobs1"))) == image_rows(results(os.path.join(tmp, "jobs3")))
    print("shards: ok")


def folders(a, tmp):
    suite = os.path.join(tmp, "suite")
    os.makedirs(os.path.join(suite, "figs", "deep"))
    os.makedirs(os.path.join(suite, ".git"))
    for name, sub in [("gimbal-lock", ""), ("identical-keys", "figs"), ("matrix-nonsense", os.path.join("figs", "deep"))]:
        for f in os.listdir(HERE):
            if f.startswith(name + "."):
                shutil.copy(os.path.join(HERE, f), os.path.join(suite, sub))
    open(os.path.join(suite, ".git", "config.json"), "w").write("{}")  # not a scenario: hidden folder
    out = os.path.join(tmp, "out")
    p = run(a.attitude, "golden", "run", suite, "--results", out, "--strict", check_status=0)
    names = sorted({i["scenario"] for i in results(out)["images"]})
    assert names == ["figs/deep/matrix-nonsense", "figs/identical-keys", "gimbal-lock"], names
    # A results folder inside the goldens is not read as scenarios.
    inside = os.path.join(suite, "golden-results")
    run(a.attitude, "golden", "run", suite, "--results", inside, "--strict", "--quiet", check_status=0)
    run(a.attitude, "golden", "run", suite, "--results", inside, "--strict", "--quiet", check_status=0)
    p = run(a.attitude, "golden", "run", suite, "--results", out, "--only", "figs/deep/matrix-nonsense", "--quiet",
            check_status=0)
    assert "2 passed" in p.stdout, p.stdout
    # A failure: its images in the same subfolder of the results; bless --from
    # puts the actual image back in the subfolder of the goldens.
    run(a.attitude, "golden", "run", suite, "--results", out, "--quiet", "--variant", "light-changed", check_status=1)
    r = results(out)
    failed = {(i["scenario"], i["backend"]): i for i in r["images"]}
    deep = failed[("figs/deep/matrix-nonsense", "gl")]
    assert deep["status"] == "failed" and deep["files"]["actual"] == "figs/deep/matrix-nonsense.gl.actual.png", deep
    for kind in ("actual", "expected", "diff"):
        assert os.path.isfile(os.path.join(out, deep["files"][kind])), deep["files"]
    copy = os.path.join(tmp, "suite-copy")
    shutil.copytree(suite, copy, ignore=shutil.ignore_patterns("golden-results"))
    run(a.attitude, "golden", "bless", copy, "--from", out, "--backend", "gl", check_status=0)
    assert open(os.path.join(copy, "figs", "deep", "matrix-nonsense.gl.png"), "rb").read() == \
        open(os.path.join(out, deep["files"]["actual"]), "rb").read()
    # An orphan in a subfolder: found, and --strict fails on it.
    shutil.copy(os.path.join(suite, "figs", "identical-keys.gl.png"), os.path.join(suite, "figs", "gone.gl.png"))
    p = run(a.attitude, "golden", "run", suite, "--results", out, "--quiet", "--strict", check_status=1)
    assert os.path.join(suite, "figs", "gone.gl.png") in p.stderr, p.stderr
    os.remove(os.path.join(suite, "figs", "gone.gl.png"))

    # Golden sets: bless into drivers/mine (this machine's renderer), then
    # put a wrong image there. The run takes the set (its record names this
    # renderer) and fails; with the record naming another renderer, DIR's
    # own golden is taken and it passes.
    p = run(a.attitude, "golden", "bless", suite, "--set", "mine", "--only", "gimbal-lock", "--backend", "gl",
            check_status=0)
    mine = os.path.join(suite, "drivers", "mine")
    assert os.path.isfile(os.path.join(mine, "gimbal-lock.gl.png")), p.stdout
    record_path = os.path.join(mine, "gimbal-lock.gl.driver.json")
    shutil.copy(os.path.join(suite, "figs", "identical-keys.gl.png"), os.path.join(mine, "gimbal-lock.gl.png"))
    run(a.attitude, "golden", "run", suite, "--results", out, "--quiet", "--only", "gimbal-lock", "--backend", "gl",
        check_status=1)
    image = results(out)["images"][0]
    assert image["golden_set"] == "mine" and image["golden"] == os.path.join(mine, "gimbal-lock.gl.png"), image
    assert "--set mine" in open(os.path.join(out, "index.html")).read()
    record = json.load(open(record_path))
    record["driver"]["renderer"] = "Some GPU 9000"
    json.dump(record, open(record_path, "w"))
    p = run(a.attitude, "golden", "run", suite, "--results", out, "--quiet", "--only", "gimbal-lock", "--backend", "gl",
            check_status=0)
    image = results(out)["images"][0]
    assert image["golden_set"] == "" and image["golden"] == os.path.join(suite, "gimbal-lock.gl.png"), image
    # A scenario file inside a set is not a case; a golden there that no
    # scenario accounts for is an orphan.
    open(os.path.join(mine, "stray.json"), "w").write("{}")
    shutil.copy(os.path.join(suite, "gimbal-lock.gl.png"), os.path.join(mine, "nothing.gl.png"))
    p = run(a.attitude, "golden", "run", suite, "--results", out, "--quiet", "--strict", check_status=1)
    assert os.path.join(mine, "nothing.gl.png") in p.stderr and "stray" not in p.stdout, (p.stdout, p.stderr)
    for bad_set in [".hidden", "a/b", "x" * 65]:
        p = run(a.attitude, "golden", "bless", suite, "--set", bad_set, check_status=2)
        assert f"--set {bad_set}:" in p.stderr, p.stderr
    print("folders: ok")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("check", choices=["must-fail-gl", "must-fail-vulkan", "deterministic", "report", "cli", "interrupt",
                                       "shards", "folders"])
    ap.add_argument("--attitude", required=True)
    ap.add_argument("--chromium", default="chromium")
    ap.add_argument("--screenshot", help="where to keep the report's screenshot")
    ap.add_argument("--fake-gl-dir", help="empty libEGL/libOSMesa/libvulkan stand-ins (tests/shot)")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="attitude-golden-") as tmp:
        if a.check.startswith("must-fail"):
            must_fail(a, tmp, a.check.split("-")[-1])
        elif a.check == "deterministic":
            deterministic(a, tmp)
        elif a.check == "report":
            report(a, tmp)
        elif a.check == "interrupt":
            interrupt(a, tmp)
        elif a.check == "shards":
            shards(a, tmp)
        elif a.check == "folders":
            folders(a, tmp)
        else:
            cli(a, tmp)


if __name__ == "__main__":
    main()
