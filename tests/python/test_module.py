"""The Python module against the library it wraps: shapes, options, errors, progress, the GIL.

Run by ctest (tests/CMakeLists.txt) with the built module on PYTHONPATH; exits 77 (skipped)
when the module or numpy is not there.
"""
import os
import signal
import tempfile
import warnings
import sys
import threading
import time
import unittest

try:
    import numpy as np
    import stinr
except ImportError as e:  # no module built (pybind11-dev / python3-dev missing) or no numpy
    print("skipped: " + str(e))
    sys.exit(77)

SHARED = os.environ.get("STINR_SHARED_DATA", "")


def small(scene="hand", frames=4, size=(32, 32), photons=200, seed=1):
    return stinr.simulate(scene=scene, frames=frames, size=size, photons=photons, seed=seed, device="cpu")


class Reconstruct(unittest.TestCase):
    def test_admm_shape_and_layout(self):
        s = small()
        r = stinr.reconstruct(s["psf"], s["meas"], method="admm", iters=20, device="cpu")
        self.assertEqual(r.shape, (4, 32, 32, 1))
        self.assertEqual(r.dtype, np.float32)
        self.assertIsInstance(r, np.ndarray)
        self.assertIsInstance(r, stinr.Reconstruction)
        self.assertTrue(np.isfinite(r).all())
        self.assertFalse(r.flags["OWNDATA"])  # a view of the library's buffer, not a copy
        self.assertEqual(r.solver, "admm")
        self.assertIsNone(r.motion)
        self.assertIsNone(r.plan)
        self.assertGreater(len(r.loss["objective"]), 2)
        self.assertLess(r.info["data_residual"], r.info["zero_residual"])
        # .info is the library's record of the run, the keys of the command line's metrics.json.
        for key in ("method", "solver", "iterations", "window", "seconds_total", "seconds_per_iteration", "tv", "mu1"):
            self.assertIn(key, r.info)

    def test_fista_matches_the_command_lines_defaults_and_improves_the_loss(self):
        s = small()
        r = stinr.reconstruct(s["psf"], s["meas"], method="fista", iters=40, truth=s["truth"], device="cpu")
        obj = r.loss["objective"]
        self.assertLess(obj[-1], obj[0])
        self.assertTrue(np.isfinite(r.loss["psnr"]).all())
        self.assertGreater(r.info["quality"]["psnr_mean"], 10)
        # The weight follows the noise as on the command line: the plan's rule for its photons.
        photons = stinr.plan(s["meas"])["photons_estimate"]
        self.assertAlmostEqual(r.info["tv"], 0.024 * photons ** -0.67, delta=1e-6)
        # Same seed, same bits.
        again = stinr.reconstruct(s["psf"], s["meas"], method="fista", iters=40, device="cpu")
        self.assertTrue(np.array_equal(np.asarray(r), np.asarray(again)))

    def test_inr_motion_and_plan(self):
        s = small(frames=4)
        r = stinr.reconstruct(s["psf"], s["meas"], method="inr", preset="tiny", iters=20, device="cpu")
        self.assertEqual(r.shape, (4, 32, 32, 1))
        self.assertEqual(r.motion.shape, (4, 32, 32, 2))
        self.assertTrue(np.isfinite(r.motion).all())
        self.assertEqual(r.info["steps"], 20)
        self.assertIsNone(r.plan)
        p = stinr.plan(s["meas"])
        self.assertIn(p["solver"], ("inr", "fista", "fista-avg", "fista-st"))
        self.assertTrue(len(p["reasons"]) > 0)
        # Out-of-range inputs are refused, as the command line's plan refuses them.
        for bad in (-1, 10**12):
            with self.assertRaisesRegex(ValueError, "saturated %d: must be a count of the measurements' values" % bad):
                stinr.plan(s["meas"], saturated=bad)
        with self.assertRaisesRegex(TypeError, "saturated=True: expected a count"):
            stinr.plan(s["meas"], saturated=True)
        with self.assertRaisesRegex(ValueError, "must be a count"):
            stinr.plan(s["meas"], saturated=10**30)
        with self.assertRaisesRegex(ValueError, "frames of at least 4x4 pixels; these are 2x2"):
            stinr.plan(np.asarray(s["meas"])[:, :2, :2])

    def test_udn_per_frame_same_bits(self):
        s = small(frames=2)
        r = stinr.reconstruct(s["psf"], s["meas"], method="udn", iters=40, lr=0.01, seed=3, device="cpu")
        self.assertEqual(r.shape, (2, 32, 32, 1))
        self.assertTrue(np.isfinite(r).all())
        self.assertGreaterEqual(float(np.min(r)), 0.0)
        self.assertEqual(r.info["preset"], "udn-small")
        self.assertEqual(r.info["batches"], 2)
        self.assertLess(r.info["data_residual"], r.info["zero_residual"])
        again = stinr.reconstruct(s["psf"], s["meas"], method="udn", iters=40, lr=0.01, seed=3, device="cpu")
        self.assertTrue(np.array_equal(np.asarray(r), np.asarray(again)))
        with self.assertRaisesRegex(TypeError, "'tv' does not apply to method 'udn'"):
            stinr.reconstruct(s["psf"], s["meas"], method="udn", tv=1e-3, device="cpu")
        # The UDN's warm start is a switch named apart from the INR's warm_start (a step count).
        w = stinr.reconstruct(s["psf"], s["meas"], method="udn", iters=5, udn_warm_start=True, device="cpu")
        self.assertTrue(w.info["udn_warm_start"])
        with self.assertRaisesRegex(TypeError, "'warm_start' does not apply to method 'udn'.*udn_warm_start"):
            stinr.reconstruct(s["psf"], s["meas"], method="udn", warm_start=True, device="cpu")
        with self.assertRaisesRegex(TypeError, "udn_warm_start=1: expected True or False"):
            stinr.reconstruct(s["psf"], s["meas"], method="udn", udn_warm_start=1, device="cpu")

    def test_checkpoint_and_resume_end_with_the_same_bits(self):
        s = small(frames=3)
        args = dict(method="inr", preset="tiny", motion=True, iters=300, device="cpu")
        full = stinr.reconstruct(s["psf"], s["meas"], **args)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "run.ckpt")

            def stop(label, it, total, loss):
                if label.startswith("inr") and it >= 40:
                    raise ValueError("enough")
            with self.assertRaisesRegex(RuntimeError, "the state is in .*run.ckpt, resume=True continues it"):
                stinr.reconstruct(s["psf"], s["meas"], checkpoint=path, checkpoint_every=10, progress=stop, **args)
            self.assertTrue(os.path.isfile(path))
            # The checkpoint is never overwritten by a new run, and a resume takes no options of its own.
            with self.assertRaisesRegex(ValueError, "holds the checkpoint of an earlier run"):
                stinr.reconstruct(s["psf"], s["meas"], checkpoint=path, **args)
            with self.assertRaisesRegex(TypeError, "resume=True takes the method's options from the checkpoint"):
                stinr.reconstruct(s["psf"], s["meas"], method="inr", checkpoint=path, resume=True, iters=5)
            with self.assertRaisesRegex(ValueError, "made from other inputs"):
                stinr.reconstruct(s["psf"], s["meas"] + 1, method="inr", checkpoint=path, resume=True, device="cpu")
            again = stinr.reconstruct(s["psf"], s["meas"], method="inr", checkpoint=path, resume=True, device="cpu")
            self.assertTrue(np.array_equal(np.asarray(again), np.asarray(full)))
            self.assertFalse(os.path.exists(path))  # removed once complete
            # A file of the user's at that path is refused, untouched.
            mine = os.path.join(d, "mine.txt")
            with open(mine, "w") as f:
                f.write("mine")
            with self.assertRaisesRegex(ValueError, "not a stinr checkpoint"):
                stinr.reconstruct(s["psf"], s["meas"], checkpoint=mine, **args)
            with open(mine) as f:
                self.assertEqual(f.read(), "mine")
            with self.assertRaisesRegex(ValueError, "only the INR"):
                stinr.reconstruct(s["psf"], s["meas"], method="fista", checkpoint=os.path.join(d, "x"), device="cpu")
            # The checkpoint's temporary (PATH.part-PID) is created exclusively: a link a user put
            # at that name is never followed, a user's own PATH.part never touched.
            victim, ck = os.path.join(d, "victim.txt"), os.path.join(d, "ck.bin")
            with open(victim, "w") as f:
                f.write("victim")
            with open(ck + ".part", "w") as f:
                f.write("mine too")
            os.symlink(victim, ck + ".part-%d" % os.getpid())
            with self.assertRaisesRegex((ValueError, RuntimeError), r"ck\.bin\.part-[0-9]+, the name of its temporary, is already there"):
                stinr.reconstruct(s["psf"], s["meas"], checkpoint=ck, checkpoint_every=10, **args)
            with open(victim) as f:
                self.assertEqual(f.read(), "victim")
            self.assertTrue(os.path.islink(ck + ".part-%d" % os.getpid()))
            os.remove(ck + ".part-%d" % os.getpid())
            stinr.reconstruct(s["psf"], s["meas"], checkpoint=ck, checkpoint_every=100, **args)
            # A checkpoint that cannot be written (over the file size limit: EFBIG, SIGXFSZ
            # ignored as the command line ignores it) is said as a UserWarning; the run goes on.
            import resource, signal
            old_limit, old_handler = resource.getrlimit(resource.RLIMIT_FSIZE), signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (1000, old_limit[1]))
            try:
                with self.assertWarnsRegex(UserWarning, "big.bin.*the run goes on"):
                    r = stinr.reconstruct(s["psf"], s["meas"], checkpoint=os.path.join(d, "big.bin"), checkpoint_every=100, **args)
            finally:
                resource.setrlimit(resource.RLIMIT_FSIZE, old_limit)
                signal.signal(signal.SIGXFSZ, old_handler)
            self.assertTrue(np.array_equal(np.asarray(r), np.asarray(full)))
            self.assertFalse(any(n.startswith("big.bin") for n in os.listdir(d)))
            with open(ck + ".part") as f:
                self.assertEqual(f.read(), "mine too")

    def test_fast_preset_and_grid_options(self):
        s = small(frames=4)
        r = stinr.reconstruct(s["psf"], s["meas"], method="inr", preset="fast", iters=20, device="cpu")
        self.assertEqual(r.shape, (4, 32, 32, 1))
        self.assertTrue(np.isfinite(np.asarray(r)).all())
        g = stinr.reconstruct(s["psf"], s["meas"], method="inr", preset="tiny", object_grid=8, motion_grid=4,
                              lr_grid=0.02, iters=5, device="cpu")
        self.assertEqual(g.shape, (4, 32, 32, 1))
        h = stinr.reconstruct(s["psf"], s["meas"], method="inr", preset="tiny", precision="fp16", iters=5, device="cpu")
        self.assertTrue(np.isfinite(np.asarray(h)).all())
        self.assertEqual(h.info["precision"], "fp16")
        with self.assertRaises(ValueError):
            stinr.reconstruct(s["psf"], s["meas"], method="inr", object_grid=-1, device="cpu")
        with self.assertRaises(ValueError):
            stinr.reconstruct(s["psf"], s["meas"], method="inr", precision="fp8", device="cpu")

    def test_auto_preset_reports_its_plan(self):
        s = small(scene="static", frames=3, photons=1000)
        r = stinr.reconstruct(s["psf"], s["meas"], method="inr", iters=30, device="cpu")
        self.assertIsNotNone(r.plan)
        self.assertEqual(r.solver, r.plan["solver"])

    def test_colour_and_mono_psf(self):
        s = stinr.simulate(scene="duck", frames=2, size=(32, 32), photons=500, channels=3, device="cpu")
        mono = s["psf"][..., :1]
        r = stinr.reconstruct(mono, s["meas"], method="wiener", device="cpu")
        self.assertEqual(r.shape, (2, 32, 32, 3))
        # numpy's layout: C-contiguous (F, H, W, C), the simulation's arrays too.
        for a in (r, s["meas"], s["truth"], s["psf"]):
            self.assertTrue(a.flags["C_CONTIGUOUS"])

    def test_weights_leave_values_out(self):
        s = small()
        w = np.ones_like(s["meas"])
        w[:, :4] = 0
        r = stinr.reconstruct(s["psf"], s["meas"], method="fista", iters=10, weights=w, device="cpu")
        self.assertTrue(np.isfinite(r).all())


class Errors(unittest.TestCase):
    def setUp(self):
        self.s = small(frames=2)

    def test_option_of_another_method(self):
        with self.assertRaisesRegex(TypeError, "'tv' does not apply to method 'wiener'"):
            stinr.reconstruct(self.s["psf"], self.s["meas"], method="wiener", tv=1e-3, device="cpu")

    def test_value_out_of_range_names_the_setting(self):
        with self.assertRaisesRegex(ValueError, "lr_object 2: must be"):
            stinr.reconstruct(self.s["psf"], self.s["meas"], method="inr", lr_object=2.0, device="cpu")
        with self.assertRaisesRegex(ValueError, "method 'nope'"):
            stinr.reconstruct(self.s["psf"], self.s["meas"], method="nope", device="cpu")

    def test_mismatched_shapes_and_bad_values(self):
        with self.assertRaisesRegex(ValueError, "psf"):
            stinr.reconstruct(np.ones((16, 16), np.float32), self.s["meas"], method="admm", device="cpu")
        bad = self.s["meas"].copy()
        bad[0, 0, 0, 0] = np.nan
        with self.assertRaisesRegex(ValueError, "NaN"):
            stinr.reconstruct(self.s["psf"], bad, method="admm", device="cpu")
        with self.assertRaisesRegex(ValueError, "all zero"):
            stinr.reconstruct(self.s["psf"], np.zeros_like(self.s["meas"]), method="fista", device="cpu")

    def test_shapes_in_numpys_order_and_dtypes_refused(self):
        m = self.s["meas"]  # (2, 32, 32, 1)
        with self.assertRaisesRegex(ValueError, r"psf \(16, 20\): its height and width must be meas's \(32, 32\) \(meas \(2, 32, 32, 1\)"):
            stinr.reconstruct(np.ones((16, 20), np.float32), m, method="admm", device="cpu")
        with self.assertRaisesRegex(ValueError, r"truth \(3, 32, 32\): must have meas's shape \(2, 32, 32, 1\)"):
            stinr.reconstruct(self.s["psf"], m, method="admm", truth=np.ones((3, 32, 32)), device="cpu")
        for bad in (m.astype(np.complex64), m.astype(object)):
            with self.subTest(dtype=bad.dtype), self.assertRaisesRegex(TypeError, "meas: an array of dtype .*expected real numbers"):
                stinr.reconstruct(self.s["psf"], bad, method="admm", device="cpu")


    def test_keyword_types_are_strict_and_named(self):
        p, m = self.s["psf"], self.s["meas"]
        for kw, err, pat in [({"iters": 20.5}, TypeError, "iters=20.5: expected an integer"),
                             ({"iters": "20"}, TypeError, "iters='20': expected an integer"),
                             ({"iters": True}, TypeError, "iters=True: expected an integer"),
                             ({"seed": -1}, ValueError, "seed=-1: must be a non-negative integer"),
                             ({"motion": "yes"}, TypeError, "motion='yes': expected True or False"),
                             ({"tv": "1e-3"}, TypeError, "tv='1e-3': expected a number"),
                             ({"motion": False, "lr_motion": 0.01}, ValueError, "lr_motion 0.01: applies to a model with motion"),
                             ({"holdout": 1e-4}, ValueError, "holdout 0.0001: holds out about")]:
            with self.subTest(kw=kw), self.assertRaisesRegex(err, pat):
                stinr.reconstruct(p, m, method="inr", preset="tiny", device="cpu", **kw)
        r = stinr.reconstruct(p, m, method="inr", preset="tiny", iters=np.int64(2), device="cpu")
        self.assertEqual(r.shape, m.shape)

    def test_weights_are_checked(self):
        p, m = self.s["psf"], self.s["meas"]
        with self.assertRaisesRegex(ValueError, "every measurement value has weight 0"):
            stinr.reconstruct(p, m, method="inr", preset="tiny", weights=np.zeros_like(m), device="cpu")
        with self.assertRaisesRegex(ValueError, "weights 2: every weight must be in \\[0, 1\\]"):
            stinr.reconstruct(p, m, method="fista", weights=np.full_like(m, 2.0), device="cpu")

    def test_evaluate_refuses_a_constant_truth(self):
        t = np.full((2, 16, 16, 1), 0.5, np.float32)
        with self.assertRaisesRegex(ValueError, "truth: the truth is constant"):
            stinr.evaluate(t, t)


class Progress(unittest.TestCase):
    def test_shown_on_stderr_by_default_silenced_by_false(self):
        import contextlib
        import io
        s = small(frames=2)
        for progress, shown in ((None, True), (False, False)):
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                stinr.reconstruct(s["psf"], s["meas"], method="fista", iters=10, device="cpu", progress=progress)
            with self.subTest(progress=progress):
                if shown and "tqdm" not in sys.modules:  # plain lines (a tqdm bar where tqdm is installed)
                    self.assertIn("stinr: fista frames 0-1: step 10 of 10, loss ", err.getvalue())
                if not shown:
                    self.assertEqual(err.getvalue(), "")
        with self.assertRaisesRegex(TypeError, "progress='yes': expected a callable, None"):
            stinr.reconstruct(s["psf"], s["meas"], method="fista", iters=10, device="cpu", progress="yes")

    def test_callback_sees_every_loop_and_can_stop_the_run(self):
        s = small(frames=2)
        seen = []
        stinr.reconstruct(s["psf"], s["meas"], method="fista", iters=30, device="cpu",
                          progress=lambda label, it, total, loss: seen.append((label, it, total, loss)))
        self.assertTrue(any(it == total == 30 for _, it, total, _ in seen))

        def stop(label, it, total, loss):
            if it >= 5:
                raise RuntimeError("enough")
        with self.assertRaisesRegex(RuntimeError, "enough"):
            stinr.reconstruct(s["psf"], s["meas"], method="inr", preset="tiny", iters=100000, device="cpu", progress=stop)

    def test_ctrl_c_stops_the_run(self):
        s = small(frames=2)
        timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        t0 = time.monotonic()
        with self.assertRaises(KeyboardInterrupt):
            stinr.reconstruct(s["psf"], s["meas"], method="inr", preset="tiny", iters=10 ** 6, device="cpu")
        timer.join()
        self.assertLess(time.monotonic() - t0, 30)

    def test_ctrl_c_in_the_warm_start_stops_within_a_second(self):
        # The default path's warm start (FISTA-TV frames, then the INR fitted to them) sees Ctrl-C too.
        s = small(frames=8, size=(96, 128), photons=50)
        fired = []
        timer = threading.Timer(1.0, lambda: (fired.append(time.monotonic()), os.kill(os.getpid(), signal.SIGINT)))
        timer.start()
        with self.assertRaisesRegex(KeyboardInterrupt, "warm start"):
            stinr.reconstruct(s["psf"], s["meas"], method="inr", motion=True, warm_start=100000, device="cpu")
        timer.join()
        self.assertLess(time.monotonic() - fired[0], 1.0)

    def test_the_gil_is_released_while_it_works(self):
        s = small(frames=2, size=(48, 48))
        ticks = []
        done = threading.Event()

        def work():
            stinr.reconstruct(s["psf"], s["meas"], method="inr", preset="tiny", iters=200, device="cpu")
            done.set()
        t = threading.Thread(target=work)
        t.start()
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.01)
        t.join()
        self.assertGreater(len(ticks), 5)  # the main thread ran while the INR trained


class Helpers(unittest.TestCase):
    def test_evaluate_and_devices(self):
        s = small(frames=2)
        m = stinr.evaluate(s["truth"], s["truth"])
        self.assertGreater(m["psnr_mean"], 60)
        self.assertAlmostEqual(m["ssim_mean"], 1.0, places=4)
        # One frame has no moving pixels: their PSNR is None, never a 0 that reads as a score.
        one = stinr.evaluate(s["truth"][:1], s["truth"][:1])
        self.assertIsNone(one["psnr_moving"])
        self.assertIsNotNone(one["psnr_static"])
        devs = stinr.devices()
        self.assertEqual(devs[-1]["name"], "cpu")
        self.assertIn("fista", stinr.methods)
        self.assertEqual(s["motion"].shape, (2, 32, 32, 2))

    def test_load_refuses_special_files_without_blocking(self):
        import tempfile
        with tempfile.TemporaryDirectory() as t:
            fifo = os.path.join(t, "p.png")
            os.mkfifo(fifo)
            with self.assertRaisesRegex(ValueError, "p.png: is a FIFO"):
                stinr.load(fifo, fifo)
            link = os.path.join(t, "u.png")
            os.symlink("/dev/urandom", link)
            with self.assertRaisesRegex(ValueError, "u.png: is a device"):
                stinr.load(link, link)

    def test_load_takes_every_preprocessing_setting(self):
        import warnings
        rng = np.random.default_rng(2)
        with tempfile.TemporaryDirectory() as t:
            meas = rng.uniform(10, 100, size=(3, 16, 20, 3)).astype(np.float32)
            psf = rng.uniform(1, 50, size=(32, 40, 3)).astype(np.float32)
            dark = np.full((16, 20, 3), 5, np.float32)
            for name, a in (("meas.npy", meas), ("psf.npy", psf), ("dark.npy", dark)):
                np.save(os.path.join(t, name), a)
            P, M, D = (os.path.join(t, n) for n in ("psf.npy", "meas.npy", "dark.npy"))
            plain = stinr.load(P, M, psf_downsample=2)
            self.assertEqual(plain["psf"].shape, (16, 20, 3))
            d = stinr.load(P, M, dark=D, flip="lr", bgr=True, psf_downsample=2)
            np.testing.assert_allclose(d["meas"], (meas - 5)[:, :, ::-1, ::-1], rtol=1e-6)
            np.testing.assert_allclose(d["psf"], plain["psf"][:, ::-1, ::-1], rtol=1e-6)
            r = stinr.load(P, M, bg_region=[0, 4, 0, 4], psf_downsample=2)
            np.testing.assert_allclose(r["meas"][0, ..., 0], np.maximum(meas[0, ..., 0] - meas[0, :4, :4, 0].mean(), 0), rtol=1e-4, atol=1e-3)
            for kw, pat in (({"flip": "up"}, "flip 'up': expected none, ud, lr or both"),
                            ({"background": "x"}, "background 'x': expected none, corner"),
                            ({"downsample": 0}, "downsample 0: must be an integer from 1 to 64"),
                            ({"bg_region": [0, 4, 0, 4], "background": "corner"}, "bg_region: give background or bg_region, not both")):
                with self.subTest(kw=kw), self.assertRaisesRegex(ValueError, pat):
                    stinr.load(P, M, **kw)
            # Saturated values (at a 16-bit file's full scale): weights 0 there, and a warning.
            sat = np.full((2, 16, 20), 1000, np.uint16)
            sat[0, 3, 4] = 65535
            np.save(os.path.join(t, "sat.npy"), sat)
            np.save(os.path.join(t, "psf1.npy"), psf[..., 0])
            with warnings.catch_warnings(record=True) as w:
                warnings.simplefilter("always")
                s = stinr.load(os.path.join(t, "psf1.npy"), os.path.join(t, "sat.npy"), psf_downsample=2)
            self.assertEqual(s["saturated"], 1)
            self.assertTrue(any("saturated" in str(x.message) for x in w))

    def test_load_raw_bayer_mosaics_of_every_pattern(self):
        # A 12-bit sensor's mosaics in 16-bit .npy files (numpy writes them): each 2x2 block to
        # its red, mean green and blue; a value at 4095 is saturated, above it refused.
        rng = np.random.default_rng(3)
        rgb = rng.integers(100, 4000, size=(2, 8, 10, 3)).astype(np.uint16)
        sites = {"rggb": ((0, 0), (1, 1)), "bggr": ((1, 1), (0, 0)), "grbg": ((0, 1), (1, 0)), "gbrg": ((1, 0), (0, 1))}
        with tempfile.TemporaryDirectory() as t:
            for pattern, ((ry, rx), (by, bx)) in sites.items():
                mosaic = np.zeros((2, 16, 20), np.uint16)
                g2 = rgb[..., 1] + 1  # the two greens differ: their mean is checked
                mosaic[:, ry::2, rx::2] = rgb[..., 0]
                mosaic[:, by::2, bx::2] = rgb[..., 2]
                mosaic[:, ry::2, 1 - rx::2] = rgb[..., 1]
                mosaic[:, 1 - ry::2, rx::2] = g2
                mosaic[1, 2 * 3 + ry, 2 * 4 + rx] = 4095  # frame 1, block (3, 4): red saturated
                M, P = os.path.join(t, pattern + ".npy"), os.path.join(t, pattern + "_psf.npy")
                np.save(M, mosaic)
                np.save(P, mosaic[0])
                with self.subTest(pattern=pattern):
                    import warnings
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        d = stinr.load(P, M, bayer=pattern, bit_depth=12)
                    self.assertEqual(d["meas"].shape, (2, 8, 10, 3))
                    want = np.stack([rgb[..., 0], (rgb[..., 1] + g2) / 2, rgb[..., 2]], -1).astype(np.float32)
                    want[1, 3, 4, 0] = 4095
                    np.testing.assert_allclose(d["meas"], want, rtol=1e-6)
                    self.assertEqual(d["saturated"], 1)
                    self.assertEqual(float(d["weights"][1, 3, 4, 0]), 0.0)
                    self.assertEqual(d["psf"].shape, (8, 10, 3))
            with self.assertRaisesRegex(ValueError, "above a 10-bit sensor's 1023"):
                stinr.load(P, M, bayer="gbrg", bit_depth=10)
            with self.assertRaisesRegex(ValueError, "bayer 'rgbg': expected none, rggb"):
                stinr.load(P, M, bayer="rgbg")

    def test_load_packed_raspberry_pi_raw(self):
        # The Pi's CSI-2 packing written by numpy, as picamera2's capture_array("raw") gives it:
        # uint8 rows of a padded stride. Unpacked, it equals the same values as a 16-bit .npy,
        # through the Bayer demosaic and the saturation mask (a value at the sensor's full scale).
        def pack(v, bits, stride):
            F, H, W = v.shape
            g = 4 if bits == 10 else 2
            q = v.reshape(F, H, W // g, g).astype(np.uint16)
            high = (q >> (bits - 8)).astype(np.uint8)
            low = np.zeros((F, H, W // g), np.uint16)
            for k in range(g):
                low |= (q[..., k] & ((1 << (bits - 8)) - 1)) << ((bits - 8) * k)
            row = np.concatenate([high, low[..., None].astype(np.uint8)], -1).reshape(F, H, -1)
            out = np.zeros((F, H, stride), np.uint8)
            out[..., :row.shape[-1]] = row
            return out
        rng = np.random.default_rng(5)
        import warnings
        with tempfile.TemporaryDirectory() as t:
            for bits, packing in ((10, "csi2p10"), (12, "csi2p12")):
                with self.subTest(packing=packing):
                    v = rng.integers(0, (1 << bits) - 1, size=(2, 12, 20)).astype(np.uint16)
                    v[1, 4, 6] = (1 << bits) - 1  # saturated
                    stride = 20 * (5 if bits == 10 else 6) // (4 if bits == 10 else 4) + 7  # padded
                    stride = -(-stride // 8) * 8
                    P, M = os.path.join(t, "psf.npy"), os.path.join(t, "meas.npy")
                    Pu, Mu = os.path.join(t, "psf16.npy"), os.path.join(t, "meas16.npy")
                    np.save(P, pack(v[:1], bits, stride)[0])
                    np.save(M, pack(v, bits, stride))
                    np.save(Pu, v[0])
                    np.save(Mu, v)
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        a = stinr.load(P, M, raw_packing=packing, raw_width=20, bayer="rggb")
                        b = stinr.load(Pu, Mu, bit_depth=bits, bayer="rggb")
                    self.assertEqual(a["meas"].shape, (2, 6, 10, 3))
                    np.testing.assert_array_equal(a["meas"], b["meas"])
                    np.testing.assert_array_equal(a["psf"], b["psf"])
                    self.assertEqual(a["saturated"], 1)
                    np.testing.assert_array_equal(a["weights"], b["weights"])
            with self.assertRaisesRegex(ValueError, "psf.npy: a row of 40 bytes holds 26 12-bit pixels, not the 30 asked for"):
                stinr.load(P, M, raw_packing="csi2p12", raw_width=30)
            with self.assertRaisesRegex(ValueError, "packed raw is one channel of bytes"):
                stinr.load(Pu, Mu, raw_packing="csi2p12")
            with self.assertRaisesRegex(ValueError, "raw_width: applies to packed raw"):
                stinr.load(Pu, Mu, raw_width=20)

    @unittest.skipUnless(SHARED and os.path.isdir(os.path.join(SHARED, "diffusercam")), "no ../shared/data")
    def test_load_the_real_capture(self):
        d = os.path.join(SHARED, "diffusercam")
        data = stinr.load(os.path.join(d, "psf_sample.tif"), os.path.join(d, "rawdata_hand_sample.tif"),
                          background="corner", downsample=16)
        self.assertEqual(data["psf"].shape[:2], data["meas"].shape[1:3])
        self.assertAlmostEqual(float(data["psf"][..., 0].sum()), 1.0, places=3)



try:
    import tifffile
except ImportError:  # Debian: python3-tifffile (scripts/setup.sh installs it)
    tifffile = None


@unittest.skipUnless(tifffile, "no tifffile (python3-tifffile)")
class TiffStacks(unittest.TestCase):
    """Multi-page TIFFs as tifffile writes them (an independent writer): every page a frame."""

    def test_video_stacks_mono_and_rgb_and_a_psf_stack(self):
        rng = np.random.default_rng(5)
        with tempfile.TemporaryDirectory() as t:
            mono = rng.integers(0, 60000, size=(6, 12, 16), dtype=np.uint16)
            rgb = rng.integers(0, 250, size=(6, 12, 16, 3), dtype=np.uint8)
            psf = rng.integers(1, 60000, size=(3, 12, 16), dtype=np.uint16)
            tifffile.imwrite(os.path.join(t, "mono.tif"), mono, photometric="minisblack")
            tifffile.imwrite(os.path.join(t, "rgb.tif"), rgb, photometric="rgb")
            tifffile.imwrite(os.path.join(t, "psf.tif"), psf, photometric="minisblack")
            # One RGB picture stored as three planes (planar-separate), as tifffile writes (3, H, W).
            tifffile.imwrite(os.path.join(t, "planar.tif"), rgb[0].transpose(2, 0, 1), photometric="rgb", planarconfig="separate")
            with tifffile.TiffFile(os.path.join(t, "mono.tif")) as f:
                self.assertEqual(len(f.pages), 6)  # six pages, not one 3-D page
            d = stinr.load(os.path.join(t, "psf.tif"), os.path.join(t, "mono.tif"))
            self.assertEqual(d["meas"].shape, (6, 12, 16, 1))
            np.testing.assert_array_equal(d["meas"][..., 0], mono.astype(np.float32))
            # The PSF stack's mean, to sum 1.
            mean = psf.astype(np.float64).mean(axis=0)
            np.testing.assert_allclose(d["psf"][..., 0], mean / mean.sum(), rtol=1e-5)
            c = stinr.load(os.path.join(t, "psf.tif"), os.path.join(t, "rgb.tif"))
            self.assertEqual(c["meas"].shape, (6, 12, 16, 3))
            np.testing.assert_array_equal(c["meas"], rgb.astype(np.float32))
            p = stinr.load(os.path.join(t, "planar.tif"), os.path.join(t, "planar.tif"))
            np.testing.assert_array_equal(p["meas"][0], rgb[0].astype(np.float32))

    def test_dng_raw_mosaics_as_libcamera_and_a_single_page_write_them(self):
        # 16-bit CFA samples with DNG's CFARepeatPatternDim, CFAPattern (0 red, 1 green, 2 blue)
        # and WhiteLevel tags: libcamera puts the raw image in a SubIFD of a thumbnail, others in
        # the first page. Each demosaics by its own pattern, 4095 is saturated, and a pattern that
        # disagrees with the one given, or a mosaic beside an unmarked file, is refused.
        rng = np.random.default_rng(9)
        raw = rng.integers(0, 4000, size=(12, 16), dtype=np.uint16)
        raw[4, 6] = 4095
        codes = {"rggb": (0, 1, 1, 2), "grbg": (1, 0, 2, 1)}
        with tempfile.TemporaryDirectory() as t:
            for pattern, cfa in codes.items():
                tags = [(33421, "H", 2, (2, 2), False), (33422, "B", 4, cfa, False), (50706, "B", 4, (1, 4, 0, 0), False),
                        (50717, "H", 1, 4095, False)]
                lc, single = os.path.join(t, pattern + "_lc.dng"), os.path.join(t, pattern + ".dng")
                with tifffile.TiffWriter(lc) as w:
                    w.write(np.zeros((6, 8, 3), np.uint8), photometric="rgb", subfiletype=1, subifds=1)
                    w.write(raw, photometric=32803, extratags=tags)
                tifffile.imwrite(single, raw, photometric=32803, extratags=tags)
                np.save(os.path.join(t, "mosaic.npy"), raw)
                want = stinr.load(os.path.join(t, "mosaic.npy"), os.path.join(t, "mosaic.npy"), bayer=pattern, bit_depth=12)
                for f in (lc, single):
                    with self.subTest(file=os.path.basename(f)):
                        with warnings.catch_warnings(record=True) as caught:
                            warnings.simplefilter("always")
                            d = stinr.load(f, f)
                        self.assertEqual(d["meas"].shape, (1, 6, 8, 3))
                        np.testing.assert_array_equal(d["meas"], want["meas"])
                        self.assertEqual(d["saturated"], 1)
                        self.assertEqual(d["bayer_from_file"], pattern)
                        self.assertTrue(any("saturated" in str(x.message) for x in caught))
            with self.assertRaisesRegex(ValueError, "grbg.dng: its CFA pattern is 'grbg', not the Bayer pattern given"):
                stinr.load(os.path.join(t, "grbg.dng"), os.path.join(t, "grbg.dng"), bayer="rggb")
            with self.assertRaisesRegex(ValueError, "is a raw mosaic \\('grbg'\\) but .*mosaic.npy is not marked as one"):
                stinr.load(os.path.join(t, "grbg.dng"), os.path.join(t, "mosaic.npy"))


if __name__ == "__main__":
    unittest.main(verbosity=2)
