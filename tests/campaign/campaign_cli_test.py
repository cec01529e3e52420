#!/usr/bin/python3
"""magadcs campaign through the command line (tests/CMakeLists.txt registers one test per case):

  campaign_cli_test.py MAGADCS CASE WORK_DIR

run_export_rerun  a campaign, its campaign.json (the shape the statistics read), rerun of a run
                  (exit 0, its figures equal bit for bit), rerun of a run not in the database
kill_resume       SIGKILL at five random moments (a start and four resumes, each killed after its
                  first commit), then a resume to the end: every run present exactly once, and every value equal to an uninterrupted
                  campaign's (so every statistic of them is too)
interrupt         SIGINT: exit status 130, the database consistent, a resume completes it; while
                  it runs, a second writer of the folder is refused and an export is not
bad_input         a dispersion on an unknown key and a negative sd (FILE:LINE: KEY), a folder
                  holding another campaign, a database of a newer schema: exit 2, nothing lost
threads           1 and 2 threads through the command line give identical databases
mpi               1 thread, 2 threads and `mpirun -n 2 --oversubscribe` give identical databases,
                  and a resume over MPI completes a campaign begun on threads (exit 77, skipped,
                  where mpirun is absent or this magadcs was built without MPI)
report            `campaign report`: the statistics and the page, its numbers those of numpy on
                  the database's values
"""
import json
import math
import os
import random
import shutil
import signal
import sqlite3
import subprocess
import sys
import time

BIN, CASE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]

# 20 min (40 to 50 min for the kills and the interrupt) of LQR on the tilted dipole: about 1 (2
# to 2.5) ms a run here, so a campaign of some thousand runs lasts a few seconds, long enough to
# be killed in the middle
SCENARIO = """name: cli-campaign
epoch: 2026-03-01T00:00:00
spacecraft:
  inertia_kgm2: [0.035, 0.034, 0.007]
  max_moment_Am2: 0.2
orbit:
  elements: {a_km: 6878.137, e: 0.001, i_deg: 97.4}
field: {model: igrf-14, kind: tilted_dipole}
attitude:
  q_bo: [0.0616, 0.0436, 0.0218, 0.9969]
  w_radps: [0.0002, -0.0001, 0.00015]
controller:
  type: lqr
  Q: [3.0e-3, 3.0e-3, 3.0e-3, 1, 1, 1]
  sample_period_s: 1.0
integrator: {method: rk4, step_s: 1}
duration_s: DURATION
output_step_s: 30
settling: {angle_deg: 5}
dispersions:
  seed: 42
  spacecraft.residual_dipole_Am2: {normal: {sd: 0.001}}
  spacecraft.inertia_kgm2: {moment_sd_rel: 0.05, axis_sd_deg: 1}
  attitude.q_bo: {rotation_deg: 5}
  epoch: {offset_s: {uniform: {lo: 0, hi: 86400}}}
"""


def fail(msg):
    print("FAIL [%s]: %s" % (CASE, msg))
    sys.exit(1)


def scenario(duration=1200):
    path = os.path.join(WORK, "scenario.yaml")
    with open(path, "w") as f:
        f.write(SCENARIO.replace("DURATION", str(duration)))
    return path


def run(*args, want=0):
    p = subprocess.run([BIN, *args], capture_output=True, text=True)
    if want is not None and p.returncode != want:
        fail("%s: exit %d, want %d\nstdout: %s\nstderr: %s" % (" ".join(args), p.returncode, want, p.stdout, p.stderr))
    return p


def rows(folder):
    """Every run's values as the database holds them: {idx: (figures..., dispersed...)}."""
    db = sqlite3.connect(os.path.join(folder, "campaign.sqlite"), isolation_level=None)
    # one read transaction: the runs and their dispersed values of the same commit (a campaign
    # may be writing beside this read)
    db.execute("BEGIN")
    cols = [r[1] for r in db.execute("PRAGMA table_info(runs)") if r[1] != "wall_time_s"]
    out = {}
    for r in db.execute("SELECT %s FROM runs ORDER BY idx" % ", ".join(cols)):
        out[r[0]] = list(r)
    for run_, name, value in db.execute("SELECT run, name, value FROM dispersed ORDER BY run, ord"):
        out[run_].append((name, value))
    n_disp = db.execute("SELECT COUNT(*) FROM dispersed").fetchone()[0]
    db.execute("COMMIT")
    db.close()
    return out, n_disp


def same_databases(a, b, n):
    ra, da = rows(a)
    rb, db_ = rows(b)
    if sorted(ra) != list(range(n)):
        fail("%s holds runs %d of %d" % (a, len(ra), n))
    if sorted(rb) != list(range(n)):
        missing = sorted(set(range(n)) - set(rb))
        fail("%s holds %d runs of %d (missing %s...)" % (b, len(rb), n, missing[:5]))
    if da != db_ or da != 14 * n:
        fail("dispersed rows: %d and %d, want %d (14 a run, each once)" % (da, db_, 14 * n))
    for i in range(n):
        # Python's floats are the stored doubles: == is equality bit for bit (no NaN is stored)
        if ra[i] != rb[i]:
            fail("run %d differs:\n%s\n%s" % (i, ra[i], rb[i]))


def case_run_export_rerun():
    sc = scenario()
    d = os.path.join(WORK, "c")
    p = run("campaign", sc, "-n", "40", "-o", d, "-j", "2")
    if "40 runs in" not in p.stderr:
        fail("no summary line: " + p.stderr)
    run("campaign", "export", d)
    j = json.load(open(os.path.join(d, "campaign.json")))
    if j["scenario"] != "cli-campaign" or j["seed"] != 42 or len(j["runs"]) != 40:
        fail("campaign.json head: %s" % {k: j[k] for k in ("scenario", "seed")})
    r0 = j["runs"][0]
    if set(r0) != {"index", "dispersed", "figures", "failure"} or r0["index"] != 0 or r0["failure"] is not None:
        fail("campaign.json run: %s" % sorted(r0))
    for key in ("settling_time_s", "final_error_rad", "peak_error_rad", "peak_moment_norm_Am2", "rms_moment_norm_Am2",
                "coil_energy_J", "detumble_time_s", "time_in_mode.lqr_s"):
        if key not in r0["figures"]:
            fail("campaign.json figures lack " + key)
    if len(r0["dispersed"]) != 14 or "epoch.offset_s" not in r0["dispersed"]:
        fail("campaign.json dispersed: %s" % sorted(r0["dispersed"]))
    p = run("campaign", "rerun", d, "--run", "17")
    if "run 17 reproduced" not in p.stderr:
        fail("rerun: " + p.stderr)
    hist = open(os.path.join(d, "run-17", "history.csv")).read().splitlines()
    if len(hist) != 1 + 1200 // 30 + 1:
        fail("rerun history has %d lines" % len(hist))
    summary = json.load(open(os.path.join(d, "run-17", "summary.json")))
    fig = j["runs"][17]["figures"]
    # the database's figure and the rerun's summary.json agree (summary.json in degrees: 1e-12
    # relative for the conversion's rounding)
    want = math.degrees(fig["final_error_rad"])
    got = summary["final_pointing_error_deg"]
    if abs(got - want) > 1e-12 * abs(want):
        fail("rerun summary.json final_error_deg %r, database %r" % (got, want))
    p = run("campaign", "rerun", d, "--run", "40", want=2)
    if "run 40 is not in the database (40 of 40 runs are)" not in p.stderr:
        fail("rerun of a missing run: " + p.stderr)


def case_kill_resume():
    sc = scenario(1200)
    n = 10000  # 5 s of campaign on 2 idle cores: each of the five rounds runs 0.1-0.8 s of it
    ref = os.path.join(WORK, "ref")
    run("campaign", sc, "-n", str(n), "-o", ref, "-j", "2")
    d = os.path.join(WORK, "killed")
    seed = int(time.time() * 1000) % 100000
    rng = random.Random(seed)
    print("kill moments from seed", seed)
    hits, counts = 0, []
    for k in range(5):
        args = ["campaign", sc, "-n", str(n), "-o", d, "-j", "2"] if k == 0 else ["campaign", "resume", d, "-j", "2"]
        before = counts[-1] if counts else 0
        p = subprocess.Popen([BIN, *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        # wait for this process's first commit (so that every kill falls in a running campaign
        # with runs behind it, also under a sanitizer's slowness), then kill at a random moment
        # of the next 0.6 s: between commits, during one, or while runs are in flight
        t0 = time.time()
        while p.poll() is None and time.time() - t0 < 60:
            if os.path.exists(os.path.join(d, "campaign.sqlite")):
                try:
                    if len(rows(d)[0]) > before:
                        break
                except sqlite3.Error:
                    pass  # the database is being created
            time.sleep(0.02)
        delay = rng.uniform(0.0, 0.6)
        time.sleep(delay)
        running = p.poll() is None
        p.send_signal(signal.SIGKILL)
        p.wait()
        hits += running
        c = len(rows(d)[0])
        counts.append(c)
        print("kill %d at %.2f s: %s, %d runs in the database" % (k, time.time() - t0, "running" if running else "had ended", c))
    if hits < 5:
        fail("only %d of 5 kills hit a running campaign: make the campaign longer" % hits)
    if any(b <= a for a, b in zip([0] + counts, counts)) or counts[-1] >= n:
        fail("runs in the database after each kill: %s" % counts)
    p = run("campaign", "resume", d, "-j", "2")
    same_databases(ref, d, n)
    print("after 5 kills and a resume: %d runs, each once, equal to the uninterrupted campaign" % n)


def case_interrupt():
    sc = scenario(3000)
    n = 3000
    d = os.path.join(WORK, "int")
    p = subprocess.Popen([BIN, "campaign", sc, "-n", str(n), "-o", d, "-j", "2", "--progress"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(0.7)
    if p.poll() is not None:
        fail("the campaign ended before the interrupt")
    # a second writer of the same folder is refused while the first runs; a reader is not
    q = run("campaign", "resume", d, want=2)
    if "in use by another magadcs campaign process" not in q.stderr:
        fail("a second writer: " + q.stderr)
    run("campaign", "export", d)
    p.send_signal(signal.SIGINT)
    err = p.communicate()[1]
    if p.returncode != 130:
        fail("exit %d after SIGINT, want 130: %s" % (p.returncode, err))
    if "interrupted" not in err or "campaign resume" not in err or "campaign: " not in err:
        fail("stderr: " + err)
    if "runs/s, ETA" not in err:
        fail("no progress bar with --progress: " + err)
    got, _ = rows(d)
    if not 0 < len(got) < n:
        fail("%d runs after the interrupt" % len(got))
    run("campaign", "resume", d)
    got, nd = rows(d)
    if sorted(got) != list(range(n)) or nd != 14 * n:
        fail("after resume: %d runs, %d dispersed rows" % (len(got), nd))


def case_bad_input():
    sc = scenario()
    text = open(sc).read()
    bad = os.path.join(WORK, "bad.yaml")
    open(bad, "w").write(text + "  spacecraft.residual_dipole_mAm2: {normal: {sd: 1}}\n")
    line = text.count("\n") + 1
    p = run("campaign", bad, "-n", "5", "-o", os.path.join(WORK, "b1"), want=2)
    if "error: %s:%d: dispersions.spacecraft.residual_dipole_mAm2: unknown key" % (bad, line) not in p.stderr:
        fail("unknown key: " + p.stderr)
    open(bad, "w").write(text.replace("sd: 0.001", "sd: -0.001"))
    p = run("campaign", bad, "-n", "5", "-o", os.path.join(WORK, "b1"), want=2)
    if "bad.yaml:22: dispersions.spacecraft.residual_dipole_Am2.normal[0]: standard deviation -0.001 is below zero" not in p.stderr:
        fail("negative sd: " + p.stderr)
    if os.path.exists(os.path.join(WORK, "b1")):
        fail("a bad scenario created the campaign folder")
    # simulate refuses the same file: the section is checked by every command
    p = run("simulate", bad, "-o", os.path.join(WORK, "sim"), want=2)
    if "standard deviation -0.001 is below zero" not in p.stderr:
        fail("simulate of a bad dispersion: " + p.stderr)
    d = os.path.join(WORK, "held")
    run("campaign", sc, "-n", "5", "-o", d)
    p = run("campaign", sc, "-n", "5", "-o", d, "--seed", "7", want=2)
    if "held: holds another campaign (scenario 'cli-campaign' from %s, seed 42" % sc not in p.stderr:
        fail("another campaign: " + p.stderr)
    db = sqlite3.connect(os.path.join(d, "campaign.sqlite"))
    db.execute("PRAGMA user_version = 9")
    db.commit()
    db.close()
    p = run("campaign", "resume", d, want=2)
    if "schema version 9 is newer than this magadcs's 1" not in p.stderr:
        fail("newer schema: " + p.stderr)
    if len(rows(d)[0]) != 5:
        fail("the refused opens changed the database")
    p = run("campaign", "resume", os.path.join(WORK, "nowhere"), want=2)
    if "no campaign here" not in p.stderr:
        fail("resume of no campaign: " + p.stderr)


def case_threads():
    sc = scenario(600)
    a, b = os.path.join(WORK, "j1"), os.path.join(WORK, "j2")
    run("campaign", sc, "-n", "200", "-o", a, "-j", "1")
    run("campaign", sc, "-n", "200", "-o", b, "-j", "2")
    same_databases(a, b, 200)


def mpirun(*args, want=0):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    p = subprocess.run(["mpirun", "--oversubscribe", "-n", "2", BIN, *args], capture_output=True, text=True, env=env,
                       timeout=240)
    if want is not None and p.returncode != want:
        fail("mpirun -n 2 %s: exit %d, want %d\nstdout: %s\nstderr: %s"
             % (" ".join(args), p.returncode, want, p.stdout, p.stderr))
    return p


def case_mpi():
    if shutil.which("mpirun") is None:
        print("SKIP: mpirun absent (Debian openmpi-bin)")
        sys.exit(77)
    sc = scenario(600)
    a, b, m = os.path.join(WORK, "j1"), os.path.join(WORK, "j2"), os.path.join(WORK, "mpi2")
    run("campaign", sc, "-n", "200", "-o", a, "-j", "1")
    run("campaign", sc, "-n", "200", "-o", b, "-j", "2")
    p = mpirun("campaign", sc, "-n", "200", "-o", m, "-j", "1", want=None)
    if p.returncode != 0 and "built without MPI" in p.stderr:
        print("SKIP: this magadcs was built without MPI")
        sys.exit(77)
    if p.returncode != 0:
        fail("mpirun: exit %d\n%s" % (p.returncode, p.stderr))
    if "over 2 MPI ranks" not in p.stderr:
        fail("the campaign did not run over two ranks: " + p.stderr)
    same_databases(a, b, 200)
    same_databases(a, m, 200)
    # a campaign begun on one thread and interrupted, resumed over MPI
    r = os.path.join(WORK, "resumed")
    run("campaign", sc, "-n", "120", "-o", r, "-j", "1")
    db = sqlite3.connect(os.path.join(r, "campaign.sqlite"))
    db.execute("UPDATE campaign SET runs = 200")  # as a campaign asked for 200 and stopped at 120
    db.commit()
    db.close()
    p = mpirun("campaign", "resume", r, "-j", "1")
    if "80 runs" not in p.stderr:
        fail("the resume over MPI ran other than the 80 missing runs: " + p.stderr)
    same_databases(a, r, 200)
    # bad input on rank 0 stops every rank with status 2 and the message
    p = mpirun("campaign", os.path.join(WORK, "nosuch.yaml"), "-n", "10", "-o", os.path.join(WORK, "x"), want=None)
    if p.returncode == 0 or "nosuch.yaml" not in p.stderr:
        fail("mpirun with a missing scenario: exit %d\n%s" % (p.returncode, p.stderr))


def case_report():
    import numpy as np
    sc = scenario(600)
    d = os.path.join(WORK, "c")
    run("campaign", sc, "-n", "300", "-o", d, "-j", "2")
    p = run("campaign", "report", d)
    html = os.path.join(d, "report", "campaign_report.html")
    if "report: " + html not in p.stdout or not os.path.isfile(html):
        fail("no report page: " + p.stdout + p.stderr)
    with open(os.path.join(d, "report", "statistics.json")) as f:
        st = json.load(f)
    con = sqlite3.connect(os.path.join(d, "campaign.sqlite"))
    v = np.array([r[0] for r in con.execute("SELECT final_error_rad FROM runs WHERE final_error_rad IS NOT NULL")])
    con.close()
    figs = st["figures"] if isinstance(st.get("figures"), dict) else {f["name"]: f for f in st["figures"]}
    fe = figs["final_error_rad"]
    pcts = {round(float(q["p"]), 6): q["value"] for q in fe["percentiles"]}
    for q in (50.0, 90.0, 99.0):
        want = float(np.percentile(v, q))
        if abs(pcts[q] - want) > 1e-12 * max(1.0, abs(want)):
            fail("p%g of final_error_rad: report %r, numpy %r" % (q, pcts[q], want))
    with open(html) as f:
        page = f.read()
    if "campaign rerun" not in page:
        fail("the page lists no rerun commands")


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
globals()["case_" + CASE]()
print("ok [%s]" % CASE)
