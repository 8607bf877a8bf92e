# SPDX-License-Identifier: MIT
"""Result.frame: the OSMesa frame of a recorded round, pixel for pixel what `bristle run --frames` writes."""
import struct
import zlib

import numpy as np
import pytest

import bristle
from conftest import cli

SCENARIO = "fig3_circle"


def read_png(path):
    """Decodes an 8-bit RGB or RGBA, non-interlaced PNG (what the renderer writes) into an H x W x C array."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    at, chunks, header = 8, [], None
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            chunks.append(body)
        at += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(b"".join(chunks))
    stride = width * channels
    out = np.zeros((height, stride), dtype=np.int32)
    previous = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int32)
        row = np.zeros(stride, dtype=np.int32)
        for x in range(stride):
            left = row[x - channels] if x >= channels else 0
            up = previous[x]
            corner = previous[x - channels] if x >= channels else 0
            if kind == 0:
                guess = 0
            elif kind == 1:
                guess = left
            elif kind == 2:
                guess = up
            elif kind == 3:
                guess = (left + up) // 2
            else:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                guess = left if pa <= pb and pa <= pc else (up if pb <= pc else corner)
            row[x] = (line[x] + guess) & 0xFF
        out[y], previous = row, row
    return out.reshape(height, width, channels).astype(np.uint8)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("frames")
    common = ("--seed", 2, "--robots", 8, "--rounds", 12, "--set", "render.trail=4")
    cli("run", SCENARIO, *common, "--frames", "--every", 5, "--size", "96x96", "--quiet", "--out", out)
    result = bristle.run(SCENARIO, seed=2, robots=8, rounds=12, set={"render.trail": 4})
    return out, result


def test_frames_equal_the_cli_frames(runs):
    out, result = runs
    index = (out / "frames" / "frames.csv").read_text().split()[1:]
    assert index, "the CLI wrote no frames"
    for line in index:
        _, round_, file = line.split(",")
        round_ = int(round_)
        theirs = read_png(out / "frames" / file)[:, :, :3]
        ours = result.frame(round_, width=96)
        assert ours.shape == (96, 96, 3) and ours.dtype == np.uint8
        assert np.array_equal(ours, theirs), f"round {round_}"


def test_frames_differ_between_rounds_and_keep_the_aspect_ratio(runs):
    _, result = runs
    first, last = result.frame(0, width=120), result.frame(result.summary["rounds"], width=120)
    assert first.shape == (120, 120, 3)
    assert not np.array_equal(first, last)
    wide = bristle.run(SCENARIO, rounds=2, set={"render.width": 400, "render.height": 200})
    assert wide.frame(1, width=300).shape == (150, 300, 3)
    assert wide.frame(1).shape == (400, 800, 3)


def test_rounds_that_were_not_recorded_are_index_errors(runs):
    _, result = runs
    with pytest.raises(IndexError, match="not recorded"):
        result.frame(result.summary["rounds"] + 1)
    with pytest.raises(IndexError):
        result.frame(-1)
    with pytest.raises(ValueError):
        result.frame(0, width=4)
