"""Writes the fuzz targets' seed corpora (tools/fuzz/run.sh): small valid inputs to mutate.
   seeds.py loaders DIR   a .npy, a PNG and a TIFF, each prefixed by its extension byte
   seeds.py options DIR   command lines and config files for the CLI fuzz target
   seeds.py checkpoint DIR   small valid checkpoint files (format 7) for the resume reader"""
import struct
import sys
import zlib


def loaders(d):
    h = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }"
    h += " " * ((64 - (10 + len(h) + 1) % 64) % 64) + "\n"
    npy = b"\x93NUMPY\x01\x00" + struct.pack("<H", len(h)) + h.encode() + struct.pack("<6f", *range(6))

    def chunk(t, b):
        return struct.pack(">I", len(b)) + t + b + struct.pack(">I", zlib.crc32(t + b))
    rows = b"".join(b"\0" + bytes([r * 40 + c for c in range(4)]) for r in range(3))
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 4, 3, 8, 0, 0, 0, 0)) +
           chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
    w, hgt = 4, 3
    pix = bytes(range(w * hgt))
    entries = [(256, 3, 1, w), (257, 3, 1, hgt), (258, 3, 1, 8), (259, 3, 1, 1), (262, 3, 1, 1), (273, 4, 1, 8),
               (277, 3, 1, 1), (278, 3, 1, hgt), (279, 4, 1, len(pix))]
    tif = b"II*\0" + struct.pack("<I", 8 + len(pix)) + pix + struct.pack("<H", len(entries))
    for tag, typ, cnt, val in entries:
        tif += struct.pack("<HHI", tag, typ, cnt) + (struct.pack("<HH", val, 0) if typ == 3 else struct.pack("<I", val))
    tif += struct.pack("<I", 0)
    for name, first, body in (("npy", 0, npy), ("png", 1, png), ("tif", 2, tif)):
        open(f"{d}/{name}", "wb").write(bytes([first]) + body)


def options(d):
    # First byte: the subcommand (0 reconstruct, 1 eval, 2 montage, 3 plan); then one
    # argument per line; "%%config" starts a config file's text.
    seeds = [
        (0, ["--psf", "p.png", "--meas", "m", "--method", "inr", "--out", "o", "--preset", "small", "--lr-object", "1e-3",
             "--frames-per-step", "2", "--ema", "0.9", "--enc-max-freq", "8", "--device", "cpu"], None),
        (0, ["--psf", "p.png", "--meas", "m", "--method", "fista", "--out", "o", "--tv", "1e-3", "--iters", "50",
             "--bg", "corner", "--downsample", "4", "--window", "0:4"], None),
        (0, ["--psf", "p.png", "--meas", "m", "--method", "admm", "--out", "o/", "--mu1", "1", "--force"], None),
        (0, ["--resume", "o", "--device", "vulkan"], None),
        (0, ["--psf=p.png", "--meas=m", "--out=o", "--checkpoint-every", "10", "--metrics-json", "m.json"], None),
        (0, [], "[reconstruct]\npsf = \"p.png\"\nmeas = \"m\"\nmethod = \"inr\"\nlr-object = 0.001\nsteps = 100\n"),
        (0, ["--method", "wiener"], "psf=p.png\nmeas=m\nout=o\n[reconstruct]\nlambda=1e-2\n"),
        (1, ["--gt", "t", "--rec", "r", "--json", "--no-fit-scale"], None),
        (1, [], "[eval]\ngt = \"t\"\nrec = \"r\"\n"),
        (2, ["--out", "m.png", "a.png", "b.npy", "--rows", "2"], None),
        (2, ["a.png"], "[montage]\nout = \"m.png\"\nrows = 1\n"),
        (3, ["--psf", "p.png", "--meas", "m", "--bg", "corner", "--downsample", "2", "--json"], None),
        (0, ["--psf", "p.png", "--meas", "m", "--method", "inr", "--out", "o", "--motion", "off", "--patience", "300"], None),
    ]
    for i, (cmd, args, cfg) in enumerate(seeds):
        text = "\n".join(args) + ("\n%%config\n" + cfg if cfg is not None else "")
        open(f"{d}/seed{i:02d}", "wb").write(bytes([cmd]) + text.encode())


def checkpoint(d):
    # The sections of src/run/checkpoint_file.cpp, each "NAME BYTES CRC32\n" and its bytes, with
    # arrays of a few floats (the reader does not know the model's size).
    def file(np_, ne, nr, nm, nh, k, hist):
        state = "".join(f"{key} {value}\n" for key, value in [
            ("version", 7), ("inputs_hash", 12345), ("window_f0", 0), ("steps_done", 0), ("rollbacks", 0),
            ("best_loss", "0x1p-3"), ("residual", "0x0p+0"), ("output_scale", "0x1.8p+1"), ("plateau_best", "inf"),
            ("plateau_step", 0), ("holdout_best", "inf"), ("holdout_step", 0), ("k", k), ("shuffle_state", 99),
            ("order_pos", 1), ("lr_scale", "0x1p+0"), ("order", "2 1 0"), ("last_batch", "1 0"), ("params", np_),
            ("ema", ne), ("rec", nr), ("motion", nm), ("holdout_params", nh), ("seconds", "0x1p+1"),
            ("history", " ".join([str(hist)] + ["0x1p+0"] * (7 * hist)))])
        options = "method inr\npreset tiny\nlr_object 0x1.0624dep-9\nmotion on\n"
        caller = "reconstruct\n--psf\np.png\n--meas\nm\n--method\ninr\n--out\no\n"
        arrays = struct.pack(f"<{3 * np_ + ne + nr + nm + nh}f", *[0.5] * (3 * np_ + ne + nr + nm + nh))
        b = b"stinr checkpoint 7\n"
        for name, body in (("options", options.encode()), ("caller", caller.encode()), ("state", state.encode()), ("arrays", arrays)):
            b += f"{name} {len(body)} {zlib.crc32(body):08x}\n".encode() + body
        return b + f"end {zlib.crc32(b):08x}\n".encode()
    for i, a in enumerate([(4, 0, 0, 0, 0, 10, 0), (3, 3, 2, 4, 3, 20, 2), (8, 0, 6, 0, 8, 0, 1)]):
        open(f"{d}/seed{i:02d}", "wb").write(file(*a))


{"loaders": loaders, "options": options, "checkpoint": checkpoint}[sys.argv[1]](sys.argv[2])
