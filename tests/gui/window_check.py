#!/usr/bin/env python3
"""Checks for the pbvr-view window test (window_test.sh), python3 stdlib only.

  window_check.py wait LOG TIMEOUT KEY=VALUE...  waits for a frame line of the
      viewer's --log that satisfies every condition (KEY>=N, KEY<=N, KEY==N,
      KEY!=N; KEY may index a list: opacity.1.1) and prints it as JSON.
  window_check.py wait-shot LOG TIMEOUT N      waits for the N-th screenshot line, prints its path.
  window_check.py wait-image LOG TIMEOUT N     the same for the N-th image (F11) line: its stem.
  window_check.py shot PNG PANEL_WIDTH        checks that the volume (left of the
      panel) and the panel (text on its background) are both on the screenshot.
  window_check.py differ A.png B.png PANEL_WIDTH MIN  the volume regions differ
      by a mean absolute difference of at least MIN (0..255).
  window_check.py same A.png B.png    the same size and the same RGB in every pixel.
"""
import json
import struct
import sys
import time
import zlib


def read_png(path):
    """8-bit RGB or RGBA, non-interlaced: rows of (r, g, b) tuples."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        sys.exit(f"{path}: unsupported PNG layout")
    channels = 4 if colour == 6 else 3
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up = previous[i]
            upleft = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - upleft
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - upleft)
                predictor = left if pa <= pb and pa <= pc else (up if pb <= pc else upleft)
                line[i] = (line[i] + predictor) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        previous = line
    return width, height, rows


def lookup(line, key):
    value = line
    for part in key.split("."):
        value = value[int(part)] if isinstance(value, list) else value[part]
    return value


def satisfied(line, condition):
    for op in (">=", "<=", "==", "!=", ">", "<"):
        if op in condition:
            key, wanted = condition.split(op, 1)
            try:
                value = float(lookup(line, key))
            except (KeyError, IndexError, TypeError):
                return False
            return {">=": value >= float(wanted), "<=": value <= float(wanted),
                    "==": value == float(wanted), "!=": value != float(wanted),
                    ">": value > float(wanted), "<": value < float(wanted)}[op]
    sys.exit(f"bad condition {condition}")


def lines(log):
    try:
        with open(log) as file:
            return [json.loads(text) for text in file if text.strip()]
    except FileNotFoundError:
        return []


def wait(log, timeout, conditions):
    deadline = time.time() + float(timeout)
    while time.time() < deadline:
        frames = [l for l in lines(log) if "frame_serial" in l]
        if frames and all(satisfied(frames[-1], c) for c in conditions):
            print(json.dumps(frames[-1]))
            return
        time.sleep(0.1)
    last = [l for l in lines(log) if "frame_serial" in l][-1:]
    sys.exit(f"timed out waiting for {conditions}; last frame line: {last}")


def wait_written(log, timeout, count, key):
    deadline = time.time() + float(timeout)
    while time.time() < deadline:
        written = [l for l in lines(log) if key in l]
        if len(written) >= int(count):
            print(written[int(count) - 1][key])
            return
        time.sleep(0.1)
    sys.exit(f"timed out waiting for {key} {count}")


def same(first, second):
    wa, ha, a = read_png(first)
    wb, hb, b = read_png(second)
    if (wa, ha) != (wb, hb):
        sys.exit(f"{first} is {wa}x{ha}, {second} {wb}x{hb}")
    differing = sum(1 for row_a, row_b in zip(a, b) for p, q in zip(row_a, row_b) if p != q)
    print(f"{first} vs {second}: {wa}x{ha}, {differing} pixels differ")
    if differing:
        sys.exit(f"{differing} of {wa * ha} pixels differ")


def regions(path, panel_width):
    width, height, rows = read_png(path)
    split = width - int(panel_width)
    image = [row[:split] for row in rows]
    panel = [row[split:] for row in rows]
    return width, height, image, panel


def check_shot(path, panel_width):
    width, height, image, panel = regions(path, panel_width)
    pixels = [p for row in image for p in row]
    background = max(set(pixels[::97]), key=pixels[::97].count)
    drawn = sum(1 for p in pixels if max(abs(a - b) for a, b in zip(p, background)) > 24)
    colours = len({(p[0] // 32, p[1] // 32, p[2] // 32) for p in pixels})
    panel_pixels = [p for row in panel for p in row]
    text = sum(1 for p in panel_pixels if min(p) > 180)  # ImGui's light text
    print(f"{path}: {width}x{height}, volume {100.0 * drawn / len(pixels):.1f}% of the image "
          f"({colours} colour cells), panel text {100.0 * text / len(panel_pixels):.2f}%")
    if drawn < 0.02 * len(pixels) or colours < 4:
        sys.exit(f"{path}: no volume in the image area")
    if text < 0.003 * len(panel_pixels):
        sys.exit(f"{path}: no panel text")


def differ(first, second, panel_width, minimum):
    _, _, a, _ = regions(first, panel_width)
    _, _, b, _ = regions(second, panel_width)
    total = count = 0
    for row_a, row_b in zip(a, b):
        for p, q in zip(row_a, row_b):
            total += sum(abs(x - y) for x, y in zip(p, q))
            count += 3
    mean = total / count
    print(f"{first} vs {second}: mean absolute difference {mean:.2f}")
    if mean < float(minimum):
        sys.exit(f"the images differ by {mean:.2f} < {minimum}")


if __name__ == "__main__":
    command, args = sys.argv[1], sys.argv[2:]
    if command == "wait":
        wait(args[0], args[1], args[2:])
    elif command == "wait-shot":
        wait_written(*args, "screenshot")
    elif command == "wait-image":
        wait_written(*args, "image")
    elif command == "same":
        same(*args)
    elif command == "shot":
        check_shot(*args)
    elif command == "differ":
        differ(*args)
    else:
        sys.exit(__doc__)
