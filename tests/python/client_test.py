#!/usr/bin/env python3
"""The Python client (clients/python) against a live gsphd on 127.0.0.1, started and stopped here:
upload -> submit -> watch (callback) -> fetch of a user's 2-D elastic disc built with h5py; the
same content twice stored once; refusals carry the server's reason; the example script runs and
writes its plot. Usage: client_test.py --gsphd PATH --example PATH (PYTHONPATH: the build's
clients/python)."""
import argparse
import hashlib
import importlib.util
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import unittest

try:
    import grpc  # noqa: F401  (python3-grpcio)
    import h5py
    import numpy as np
    from gsph_client import Client, GsphError, job_state_name
except ImportError as e:  # a clear reason, not a skip: CI installs these
    sys.exit(f"client_test: {e}; install python3-grpcio python3-h5py python3-numpy python3-matplotlib "
             "(scripts/install_deps.sh) and put build/release/clients/python on PYTHONPATH")

TOKEN = "python-client-test-token-0123"
ARGS = None


def load_example():
    spec = importlib.util.spec_from_file_location("elastic_disc", ARGS.example)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


class LiveServer:
    def __init__(self):
        self.dir = tempfile.mkdtemp(prefix="gsph-pytest-")
        self.data = os.path.join(self.dir, "data")
        self.proc = subprocess.Popen(
            [ARGS.gsphd, "--address", "127.0.0.1:0", "--data-dir", self.data, "--token", TOKEN, "--workers", "1",
             "--threads-per-job", "1", "--progress-period", "0.05", "--log-level", "warn"],
            stdout=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        m = re.search(r"listening on port (\d+)", line)
        if not m:
            self.stop()
            raise RuntimeError(f"gsphd did not start: {line!r}")
        self.address = f"127.0.0.1:{m.group(1)}"

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        shutil.rmtree(self.dir, ignore_errors=True)


class ClientAgainstLiveServer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = LiveServer()
        cls.client = Client(cls.server.address, token=TOKEN)
        cls.tmp = tempfile.mkdtemp(prefix="gsph-pyclient-")
        cls.example = load_example()

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def stored_files(self):
        d = os.path.join(self.server.data, "inputs")
        return sorted(f for f in os.listdir(d) if f.endswith(".h5"))

    def test_upload_submit_watch_fetch_a_users_disc(self):
        body = os.path.join(self.tmp, "disc.h5")
        count = self.example.build_disc(body, dx=0.01)
        stored = self.client.upload(body)
        with open(body, "rb") as f:
            self.assertEqual(stored.id, "sha256:" + hashlib.sha256(f.read()).hexdigest())
        self.assertEqual((stored.particle_count, stored.dimension), (count, 2))
        # The same content again: the same id, stored once (sent again under another name too).
        self.assertEqual(self.client.upload(body).id, stored.id)
        copy = os.path.join(self.tmp, "copy.h5")
        shutil.copy(body, copy)
        self.assertEqual(self.client.upload(copy, name="copy.h5").id, stored.id)
        self.assertEqual(self.stored_files().count("sha256-" + stored.id[7:] + ".h5"), 1)
        self.assertIn(stored.id, [i.id for i in self.client.inputs().inputs])

        spec = {"scene": "initial_conditions", "dimension": 2, "inputFile": stored.id,
                "scheme": {"interpolation": "auto"}, "tEnd": 1e-3, "outputInterval": 5e-4}
        job = self.client.submit(spec)
        self.assertTrue(job.id.startswith("job-"))
        kinds, health = [], []

        def on_event(ev):
            kinds.append(ev.WhichOneof("event"))
            if ev.HasField("progress") and ev.progress.HasField("health"):
                health.append(ev.progress.health)

        final = self.client.watch(job.id, callback=on_event)
        self.assertEqual(job_state_name(final.state), "SUCCEEDED", final.message)
        # The current state first; a job that had already ended when the watch attached gives
        # its newest progress, then the final state, and nothing else (docs/service.md, WatchJob).
        if kinds[0] != "job":
            self.assertEqual(kinds, ["progress", "job"])
        self.assertIn("progress", kinds)
        # The run's health comes with the progress: a small breathing disc stays intact.
        self.assertTrue(health)
        self.assertTrue(health[-1].has_bonds)
        self.assertLess(health[-1].max_bond_stretch, 1.5)
        self.assertNotIn("warning", final.final_verdict)
        self.assertAlmostEqual(final.t, 1e-3, delta=1e-12)

        out = os.path.join(self.tmp, "fetched")
        paths = self.client.fetch(job.id, out)
        self.assertEqual(sorted(os.path.basename(p) for p in paths), sorted(final.result_files))
        server_dir = os.path.join(self.server.data, "jobs", job.id)
        for p in paths:  # byte for byte what the server wrote
            with open(p, "rb") as a, open(os.path.join(server_dir, os.path.basename(p)), "rb") as b:
                self.assertEqual(a.read(), b.read(), p)
        last = sorted(p for p in paths if p.endswith(".h5"))[-1]
        with h5py.File(last, "r") as f:
            self.assertEqual(int(f.attrs["particle_count"]), count)
            self.assertEqual(sorted(f["ids"][...].tolist()), list(range(count)))
            self.assertAlmostEqual(float(f.attrs["time"]), 1e-3, delta=1e-12)
            self.assertTrue(np.all(np.isfinite(f["position"][...])))

    def test_refusals_carry_the_servers_reason(self):
        with self.assertRaises(GsphError) as e:
            self.client.submit({"scene": "sound_wave", "sceneParameters": {"n": 5}})
        self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("n", e.exception.message)
        self.assertIn("16", e.exception.message)  # the allowed range
        junk = os.path.join(self.tmp, "junk.h5")
        with open(junk, "wb") as f:
            f.write(b"x" * 3000)
        before = self.stored_files()
        with self.assertRaises(GsphError) as e:
            self.client.upload(junk)
        self.assertEqual(e.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("not a readable HDF5 file", e.exception.message)
        self.assertEqual(self.stored_files(), before)
        with Client(self.server.address, token="wrong-token-0123456789") as bad, self.assertRaises(GsphError) as e:
            bad.jobs()
        self.assertEqual(e.exception.code, grpc.StatusCode.UNAUTHENTICATED)
        with self.assertRaises(Exception):  # a misspelt field is caught before any call
            Client.spec({"scene": "sound_wave", "tEndd": 1})

    def test_dry_run_estimates_without_a_job(self):
        before = len(self.client.jobs())
        est = self.client.submit({"scene": "sound_wave", "sceneParameters": {"n": 100}, "tEnd": 0.5}, dry_run=True)
        self.assertEqual(est.id, "")
        self.assertEqual(est.estimate.particle_count, 100)
        self.assertGreater(est.estimate.steps, 0)
        self.assertGreater(est.estimate.cpu_seconds, 0)
        self.assertEqual(len(self.client.jobs()), before)

    def test_example_script_runs_and_plots(self):
        out = os.path.join(self.tmp, "example")
        env = dict(os.environ, GSPH_TOKEN=TOKEN, MPLBACKEND="Agg")
        r = subprocess.run([sys.executable, ARGS.example, "--server", self.server.address, "--out", out,
                            "--dx", "0.01", "--t-end", "1e-3"], env=env, capture_output=True, text=True, timeout=240)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        png = os.path.join(out, "disc.png")
        self.assertIn("plot: " + png, r.stdout)
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--gsphd", required=True)
    p.add_argument("--example", required=True)
    ARGS, rest = p.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
