#!/usr/bin/env python3
"""Decodes a `candump -L` log with config/can/wavecue_canopen.dbc, without cantools
(python3-cantools is not packaged in Debian 12). A minimal DBC reader: BO_/SG_ lines, little-
endian (@1) signals, signed/unsigned, factor/offset, VAL_ tables. Prints one line per frame,
and with --check exits non-zero if any frame's id is not in the DBC or its length differs.
Usage: decode_log.py [--dbc FILE] [--check] [--quiet] LOG"""
import re
import sys

args = sys.argv[1:]
dbc_path = "config/can/wavecue_canopen.dbc"
check = "--check" in args
quiet = "--quiet" in args
if "--dbc" in args:
    dbc_path = args[args.index("--dbc") + 1]
    del args[args.index("--dbc"):args.index("--dbc") + 2]
args = [a for a in args if a not in ("--check", "--quiet")]
if len(args) != 1:
    sys.exit(__doc__)

msgs, vals, cur = {}, {}, None
for line in open(dbc_path):
    m = re.match(r"BO_ (\d+) (\w+): (\d+) (\w+)", line)
    if m:
        cur = {"name": m[2], "dlc": int(m[3]), "sigs": []}
        msgs[int(m[1])] = cur
        continue
    m = re.match(r"\s+SG_ (\w+) : (\d+)\|(\d+)@1([+-]) \(([^,]+),([^)]+)\)", line)
    if m and cur is not None:
        cur["sigs"].append((m[1], int(m[2]), int(m[3]), m[4] == "-", float(m[5]), float(m[6])))
        continue
    m = re.match(r'VAL_ (\d+) (\w+) (.*);', line)
    if m:
        vals[(int(m[1]), m[2])] = {int(k): v for k, v in re.findall(r'(\d+) "([^"]*)"', m[3])}

bad = decoded = 0
for line in open(args[0]):
    m = re.match(r"\(([\d.]+)\) (\S+) ([0-9A-Fa-f]+)(##?)([0-9A-Fa-f]*)", line)
    if not m:
        continue
    cid, sep, payload = int(m[3], 16), m[4], m[5]
    if sep == "##":
        payload = payload[1:]  # FD flags nibble
    data = bytes.fromhex(payload)
    msg = msgs.get(cid) if len(m[3]) <= 3 else None
    if msg is None or msg["dlc"] != len(data):
        bad += 1
        if not quiet:
            print(f"{m[1]} {m[2]} {cid:03X} len {len(data)}: NOT IN DBC")
        continue
    decoded += 1
    raw = int.from_bytes(data, "little") if data else 0
    parts = []
    for name, start, size, signed, factor, offset in msg["sigs"]:
        v = (raw >> start) & ((1 << size) - 1)
        if signed and v >> (size - 1):
            v -= 1 << size
        label = vals.get((cid, name), {}).get(v)
        phys = v * factor + offset
        parts.append(f"{name}={label if label else (f'{phys:.6f}' if factor != 1 else v)}")
    if not quiet:
        print(f"{m[1]} {m[2]} {msg['name']} " + " ".join(parts))
print(f"decoded {decoded} frames, {bad} not in the DBC", file=sys.stderr)
sys.exit(1 if check and bad else 0)
