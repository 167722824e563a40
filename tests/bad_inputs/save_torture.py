#!/usr/bin/env python3
"""Reduced save torture against the binary (issue 13): every truncation and a seeded sample of
bit flips of a small golden save must make `save info` exit 2 with a message and leave the file
byte-identical; kill -9 during autosaving headless runs, a few dozen times, must always leave a
save that loads (PATH, or PATH.bak in the rename window). Under 30 s.

usage: save_torture.py PATH_TO_dodgeball [--sanitizer]
--sanitizer (the ASan build, whose every process start costs ~0.3 s): every 10th truncation and
30 flips, so it stays under a minute there too.
"""
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

BIN = os.path.abspath(sys.argv[1])
WORK = tempfile.mkdtemp(prefix="dodge-torture-")
SANITIZER = "--sanitizer" in sys.argv[2:]
STRIDE = 10 if SANITIZER else 1
FLIPS = 30 if SANITIZER else 150
KILLS = 10 if SANITIZER else 20
rng = random.Random(13)
failures = []


def info(p):
    r = subprocess.run([BIN, "save", "info", p], capture_output=True, timeout=15)
    return r.returncode, r.stderr.decode("utf-8", "replace")


def refused(data, label):
    p = os.path.join(WORK, f"bad-{abs(hash(label))}.dbsave")
    with open(p, "wb") as f:
        f.write(data)
    code, err = info(p)
    if code != 2 or not err.startswith("dodgeball: "):
        failures.append(f"{label}: exit {code}, stderr {err.strip()!r}")
    elif open(p, "rb").read() != data:
        failures.append(f"{label}: the file was modified")
    os.unlink(p)


def main():
    start = time.monotonic()
    golden = os.path.join(WORK, "golden.dbsave")
    subprocess.run([BIN, "--headless", "--ticks", "40", "--state", "paper", "--zones", "2",
                    "--player", "random", "--save", golden], check=True,
                   stdout=subprocess.DEVNULL)
    data = open(golden, "rb").read()
    code, err = info(golden)
    assert code == 0, err
    with ThreadPoolExecutor(4) as pool:  # one process per case; they only read
        list(pool.map(lambda n: refused(data[:n], f"truncated to {n} bytes"), range(0, len(data), STRIDE)))
    truncs = time.monotonic() - start
    bits = rng.sample(range(len(data) * 8), FLIPS)

    def flip(bit):
        flipped = bytearray(data)
        flipped[bit // 8] ^= 1 << (bit % 8)
        refused(bytes(flipped), f"bit {bit} flipped")
    with ThreadPoolExecutor(4) as pool:
        list(pool.map(flip, bits))
    flips = time.monotonic() - start - truncs
    save = os.path.join(WORK, "killed.dbsave")
    for i in range(KILLS):
        p = subprocess.Popen([BIN, "--headless", "--ticks", "1000000000", "--player", "random",
                              "--state", "paper", "--zones", "3", "--save", save,
                              "--autosave", "0.01"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(0.15 + rng.random() * 0.25)
        p.kill()
        p.wait()
        if not os.path.exists(save) and not os.path.exists(save + ".bak"):
            continue  # killed before the first write: nothing to lose yet
        code, err = info(save)
        if code != 0:
            failures.append(f"kill -9 #{i}: the save does not load: {err.strip()}")
    kills = time.monotonic() - start - truncs - flips
    print(f"golden save {len(data)} bytes: {len(range(0, len(data), STRIDE))} truncations "
          f"{truncs:.1f} s, {FLIPS} bit flips {flips:.1f} s, "
          f"{KILLS} kill -9 {kills:.1f} s")
    for f in failures[:20]:
        print("FAIL: " + f)
    if failures:
        print(f"FAIL: {len(failures)} case(s)")
        return 1
    print("all ok")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    finally:
        shutil.rmtree(WORK, ignore_errors=True)
