#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Collects the mcu replays into OUT_DIR/mcu.json and OUT_DIR/mcu.md, and (with --docs PAGE)
rewrites the "On a Cortex-M0+" section of docs/budgets.md from them.

Usage: report.py OUT_DIR MCU_BUILD_DIR [--docs docs/budgets.md]
OUT_DIR holds BEHAVIOR.out (the firmware's output) and BEHAVIOR.rec.json (the recorder's line)."""
import argparse
import json
import os
import statistics
import subprocess
import sys

BEHAVIORS = [("rendezvous_leader", "A"), ("follow_leader", "B"), ("circle", "C"), ("com_rendezvous", "D"),
             ("scripted", "-")]
FLASH_SECTIONS = (".text", ".ARM.extab", ".ARM.exidx", ".data", ".tdata")
RAM_SECTIONS = (".data", ".tdata", ".tbss", ".bss")
# Cortex-M0+ parts (and the emulated Cortex-M0), from their datasheets: flash and SRAM in bytes.
PARTS = [
    ("STM32L011K4", "Cortex-M0+", 16 * 1024, 2 * 1024, "ST DS11983, STM32L011x3/x4 datasheet"),
    ("STM32C011F6", "Cortex-M0+", 32 * 1024, 6 * 1024, "ST DS13867, STM32C011x4/x6 datasheet"),
    ("STM32G031K8", "Cortex-M0+", 64 * 1024, 8 * 1024, "ST DS12992, STM32G031x4/x6/x8 datasheet"),
    ("nRF51822-QFAA", "Cortex-M0 (the emulated micro:bit part)", 256 * 1024, 16 * 1024,
     "Nordic nRF51822 Product Specification v3.4"),
    ("ATSAMD21G18A", "Cortex-M0+", 256 * 1024, 32 * 1024, "Microchip SAM D21/DA1 Family Data Sheet DS40001882"),
    ("RP2040", "2x Cortex-M0+", None, 264 * 1024, "Raspberry Pi RP2040 Datasheet (external QSPI flash, up to 16 MB)"),
]


def fail(message):
    sys.stderr.write("mcu report.py: " + message + "\n")
    sys.exit(2)


def sections(elf):
    try:
        text = subprocess.run(["arm-none-eabi-size", "-A", elf], check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as error:
        fail(f"{elf}: {error}")
    sizes = {}
    for line in text.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith(".") and parts[1].isdigit():
            sizes[parts[0]] = int(parts[1])
    return sizes


def image_sizes(elf):
    s = sections(elf)
    return sum(s.get(k, 0) for k in FLASH_SECTIONS), sum(s.get(k, 0) for k in RAM_SECTIONS)


def parse_out(path):
    calls_c, calls_d, summary, mismatch, notes = [], [], None, None, []
    try:
        with open(path) as f:
            for line in f:
                words = line.split()
                if not words:
                    continue
                if words[0] == "call":
                    calls_c.append(int(words[3]))
                    calls_d.append(int(words[4]))
                elif words[0] == "summary":
                    summary = {words[i]: int(words[i + 1]) for i in range(1, len(words) - 1, 2)}
                elif words[0] == "mismatch":
                    mismatch = {"robot": int(words[1]), "round": int(words[2]), "field": words[3],
                                "host": words[4].split("=", 1)[1], "mcu": words[5].split("=", 1)[1]}
                elif words[0] == "note":
                    notes.append(" ".join(words[1:]))
    except OSError as error:
        fail(f"{path}: {error}")
    if summary is None:
        fail(f"{path}: no summary line (the replay did not finish)")
    return calls_c, calls_d, summary, mismatch, notes


def fits(entry, part):
    _, _, flash, ram, _ = part
    return (flash is None or entry["flash_bytes"] <= flash) and entry["ram_per_robot_bytes"] <= ram


def markdown(doc):
    lines = []
    w = lines.append
    w("| behavior | scenario (n, rounds) | flash bytes: image / behavior / harness | RAM per robot: static + heap peak + stack peak = total | instructions per Communicate: median / max | instructions per Decide: median / max | replay |")
    w("|---|---|---|---|---|---|---|")
    for e in doc["behaviors"]:
        replay = (f"identical, {e['replay_rounds']} rounds x {e['robots']} robots" if e["replay_identical"]
                  else f"{e['mismatches']} mismatches, first: robot {e['first_mismatch']['robot']} round "
                       f"{e['first_mismatch']['round']} {e['first_mismatch']['field']}")
        w(f"| {e['behavior']} | {e['scenario']} ({e['robots']}, {e['replay_rounds']}) | {e['flash_bytes']:,} / "
          f"{e['behavior_flash_bytes']:,} / {e['harness_flash_bytes']:,} | {e['static_ram_bytes']:,} + "
          f"{e['heap_peak_bytes']:,} + {e['stack_peak_bytes']:,} = {e['ram_per_robot_bytes']:,} | "
          f"{e['communicate_instructions_median']:,} / {e['communicate_instructions_max']:,} | "
          f"{e['decide_instructions_median']:,} / {e['decide_instructions_max']:,} | {replay} |")
    lines.append("")
    w("| part | core | flash | SRAM | datasheet | " + " | ".join(e["behavior"] for e in doc["behaviors"]) + " |")
    w("|---|---|---|---|---|" + "---|" * len(doc["behaviors"]))
    for part in PARTS:
        name, core, flash, ram, source = part
        cells = ["fits" if fits(e, part) else "no" for e in doc["behaviors"]]
        w(f"| {name} | {core} | {'external' if flash is None else f'{flash // 1024} KB'} | {ram // 1024} KB | {source} | "
          + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("out")
    parser.add_argument("build")
    parser.add_argument("--docs")
    args = parser.parse_args()
    harness_flash, harness_ram = image_sizes(os.path.join(args.build, "mcu", "mcu_harness.elf"))
    doc = {"machine": "qemu-system-arm -machine microbit (nRF51822, Cortex-M0, ARMv6-M), SRAM enlarged to 256 KB",
           "compiler": "arm-none-eabi-g++ -mcpu=cortex-m0plus -mthumb -mfloat-abi=soft -Os, newlib-nano, --gc-sections",
           "counting": "-icount shift=8: 256 ns of virtual time per instruction, read from nRF51 TIMER0 (16 MHz, "
                       "4.096 ticks per instruction) before and after each call; the 3 instructions of the read subtracted",
           "harness_flash_bytes": harness_flash, "harness_static_ram_bytes": harness_ram, "behaviors": []}
    for name, letter in BEHAVIORS:
        rec_path = os.path.join(args.out, name + ".rec.json")
        try:
            with open(rec_path) as f:
                rec = json.load(f)
        except (OSError, ValueError) as error:
            fail(f"{rec_path}: {error}")
        calls_c, calls_d, summary, mismatch, notes = parse_out(os.path.join(args.out, name + ".out"))
        flash, ram = image_sizes(os.path.join(args.build, "mcu", f"mcu_{name}.elf"))
        static = ram - harness_ram
        entry = {
            "behavior": name, "algorithm": letter, "scenario": rec["scenario"], "robots": summary["robots"],
            "flash_bytes": flash, "behavior_flash_bytes": flash - harness_flash, "harness_flash_bytes": harness_flash,
            "static_ram_bytes": static, "heap_peak_bytes": summary["heap_peak"], "heap_state_bytes": summary["heap_state"],
            "heap_setup_peak_bytes": summary["heap_setup_peak"], "stack_peak_bytes": summary["stack_peak"],
            "ram_per_robot_bytes": static + summary["heap_peak"] + summary["stack_peak"],
            "communicate_instructions_median": int(statistics.median(calls_c)),
            "communicate_instructions_max": max(calls_c),
            "decide_instructions_median": int(statistics.median(calls_d)), "decide_instructions_max": max(calls_d),
            "replay_rounds": summary["rounds"], "replay_robot_rounds": summary["rounds"] * summary["robots"],
            "replay_identical": summary["mismatches"] == 0, "mismatches": summary["mismatches"],
            "first_mismatch": mismatch, "notes": notes,
        }
        doc["behaviors"].append(entry)
    table = markdown(doc)
    for path, text in ((os.path.join(args.out, "mcu.json"), json.dumps(doc, indent=2) + "\n"),
                       (os.path.join(args.out, "mcu.md"), table)):
        with open(path + ".tmp", "w") as f:
            f.write(text)
        os.replace(path + ".tmp", path)
    if args.docs:
        update_docs(args.docs, doc, table)
    print(table, end="")


BEGIN = "<!-- mcu-budget: begin (scripts/mcu-budget writes this section from mcu.json) -->"
END = "<!-- mcu-budget: end -->"


def update_docs(page, doc, table):
    with open(page) as f:
        text = f.read()
    section = "\n".join([
        BEGIN, "## On a Cortex-M0+", "",
        "Generated by `scripts/mcu-budget OUT_DIR --docs docs/budgets.md` from `OUT_DIR/mcu.json`. Each behavior is "
        "cross-compiled from the same sources (" + doc["compiler"] + ") into its own replay image and run in " +
        doc["machine"] + ". A host run of the shipped scenario (seed 1, sigma 0, stopped by its evaluator as "
        "`bristle run` is) records every robot's readings, beacon readings, inbox and round with its messages, "
        "commands and statuses (`bristle_mcu_record`); the firmware replays each robot into its controller and "
        "compares all three bit for bit.", "",
        "- Flash: `.text` + `.ARM.extab` + `.ARM.exidx` + `.data` + `.tdata` of the linked image. The harness alone "
        f"(an idle controller: startup, semihosting, recording reader, Params, malloc, C++ runtime) is "
        f"{doc['harness_flash_bytes']:,} bytes; \"behavior\" is the image minus that.",
        "- RAM per robot: the behavior's static RAM (its image's `.data`/`.bss`/TLS beyond the harness's "
        f"{doc['harness_static_ram_bytes']:,} bytes, which are mostly the replay's 16 KB block buffer and its "
        "64-message inbox copy), plus the heap high-water mark of one robot (its controller object, containers "
        "and per-call scratch, the most of any robot of the run; malloc_usable_size through operator new), plus the "
        "stack high-water mark below the harness's main loop (painted and scanned per robot).",
        "- Instructions: " + doc["counting"] + ". Validated once on a known loop (a bare test program on the same machine and counter) (`subs; bne`, 2 instructions per "
        "iteration: 1,000,000 iterations read 8,192,029 ticks = 2,000,007 instructions, the 7 being the call; "
        "every extra iteration adds exactly 2). The counts include the calls into the replay's Perception (a table "
        "lookup each, as a robot's driver buffer would be). Instructions, not cycles: a Cortex-M0+ takes 1 cycle "
        "for most, 2 for loads, stores and taken branches.", "",
        table.rstrip("\n"), "",
        "A part \"fits\" when the image's flash and the RAM per robot fit its datasheet sizes (the harness's replay "
        "buffers left out, a robot's radio driver keeps its own inbox). Soft-float doubles are the main cost: every "
        "reading, filter and comparison is a libgcc call.",
        END])
    if BEGIN in text and END in text:
        start = text.index(BEGIN)
        end = text.index(END) + len(END)
        text = text[:start] + section + text[end:]
    else:
        marker = "\n## The commands"
        at = text.index(marker) if marker in text else len(text)
        text = text[:at].rstrip("\n") + "\n\n" + section + "\n" + text[at:]
    with open(page + ".tmp", "w") as f:
        f.write(text)
    os.replace(page + ".tmp", page)


if __name__ == "__main__":
    main()
