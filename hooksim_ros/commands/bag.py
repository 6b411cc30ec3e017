"""``hooksim record``, ``hooksim replay``, ``hooksim bag info|export|repair``: MCAP bags, rosbag2 layout.

rclpy and the MCAP modules are imported inside the handlers only (``hooksim --help`` stays fast).
``python -m hooksim_ros.commands.bag record ...`` runs these commands without loading the rest of the
``hooksim`` command line (a quicker start for recorder child processes).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from hooksim_core.cli import Parser, finite_float, positive_float, positive_int, print_json


def _non_negative_float(text: str) -> float:
    value = finite_float(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text!r}")
    return value


def cmd_record(args: argparse.Namespace) -> int:
    from hooksim_ros.bag.recorder import record

    summary = record(
        args.out,
        args.topics,
        all_topics=args.all,
        exclude=args.exclude,
        duration_s=args.duration,
        time_source=args.time_source,
        chunk_size=args.chunk_size,
        compression=args.compression,
        flush_interval_s=args.flush_interval,
        qos_depth=args.qos_depth,
        overwrite=args.overwrite,
    )
    if args.json:
        print_json(summary)
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    from hooksim_ros.bag.player import parse_remaps, replay

    remaps = [item for group in (args.remap or []) for item in group]
    summary = replay(
        args.file,
        rate=args.rate,
        loop=args.loop,
        clock=args.clock,
        clock_hz=args.clock_hz,
        topics=args.topics,
        start_offset_s=args.start_offset,
        remap=parse_remaps(remaps),
        qos_depth=args.qos_depth,
        delay_s=args.delay,
        wait_for_subscribers_s=args.wait_for_subscribers,
        ack_timeout_s=args.ack_timeout,
    )
    if args.json:
        print_json(summary)
    return 0


def cmd_info(args: argparse.Namespace) -> int:
    from hooksim_ros.bag.info import bag_info, format_info

    info = bag_info(args.file)
    if args.json:
        print_json(info)
    else:
        print(format_info(info))
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    from hooksim_ros.bag.export import export_csv

    result = export_csv(args.file, args.topic, args.csv, max_array=args.max_array)
    if args.json:
        print_json(result)
    else:
        print(
            f"wrote {result['rows']} rows x {result['columns']} columns of {result['topic']} "
            f"to {result['csv']}"
        )
    return 0


def cmd_repair(args: argparse.Namespace) -> int:
    from hooksim_ros.bag.repair import repair

    result = repair(args.file, args.out, force=args.force)
    if args.json:
        print_json(result)
    elif not result["repaired"]:
        print(f"{args.file}: {result['reason']}; nothing to do (--force rewrites it anyway)")
    else:
        print(
            f"{result['out']}: rewritten with {result['messages']} messages "
            f"on {result['topics']} topics "
            f"({result['reason']}; {result['dropped_bytes']} bytes after the last complete record dropped)"
        )
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    rec = sub.add_parser(
        "record",
        help="record ROS topics to an MCAP bag (rosbag2 layout)",
        description="Record ROS 2 topics to an MCAP file in rosbag2's layout (ros2msg schemas, cdr "
        "messages, offered QoS and type hash per channel, a rosbag2 metadata record, zstd chunks), readable "
        "by Foxglove, ros2 bag and 'hooksim replay'. Topics that appear while recording are picked up. "
        "Ctrl-C or SIGTERM ends the recording and finishes the file; after a crash 'hooksim bag repair' "
        "completes it.",
    )
    rec.add_argument("--topics", nargs="+", metavar="T", help="topics to record (e.g. /sea_state /clock)")
    rec.add_argument("--all", action="store_true", help="record every topic (hidden /_... topics excepted)")
    rec.add_argument("--exclude", metavar="REGEX", help="with --all: leave out topics matching this regex")
    rec.add_argument("--out", required=True, metavar="FILE.mcap", help="the MCAP file to write")
    rec.add_argument("--overwrite", action="store_true", help="replace FILE.mcap if it exists")
    rec.add_argument(
        "--duration", type=positive_float, metavar="S", help="stop after S seconds of wall-clock time [s]"
    )
    rec.add_argument(
        "--time-source",
        choices=("auto", "wall", "sim"),
        default="auto",
        help="log time of each message: receive time on the wall clock [ns since 1970], the latest /clock "
        "time (sim), or auto: sim if /clock has a publisher at the first message (default: auto)",
    )
    rec.add_argument(
        "--chunk-size",
        type=positive_int,
        default=1024 * 1024,
        metavar="BYTES",
        help="uncompressed chunk size [bytes] (default: 1048576)",
    )
    rec.add_argument(
        "--compression",
        choices=("zstd", "lz4", "none"),
        default="zstd",
        help="chunk compression (default: zstd)",
    )
    rec.add_argument(
        "--flush-interval",
        type=positive_float,
        default=1.0,
        metavar="S",
        help="write the chunk in progress at least this often [s]: at most this much is lost if the recorder "
        "is killed (default: 1.0)",
    )
    rec.add_argument(
        "--qos-depth",
        type=positive_int,
        default=1000,
        metavar="N",
        help="keep-last depth of the recorder's subscriptions [messages] (default: 1000)",
    )
    rec.add_argument("--json", action="store_true", help="print a JSON summary at the end")
    rec.set_defaults(handler=cmd_record)

    play = sub.add_parser(
        "replay",
        help="publish the messages of an MCAP bag with their recorded timing",
        description="Publish the messages of an MCAP bag (ROS 2 profile) in log-time order with the recorded "
        "timing and QoS. A message type that is not installed is skipped with a warning.",
    )
    play.add_argument("file", metavar="FILE.mcap", help="the bag to play")
    play.add_argument(
        "--rate", type=positive_float, default=1.0, metavar="R", help="playback speed factor [-] (default: 1)"
    )
    play.add_argument("--loop", action="store_true", help="start over at the end, until Ctrl-C")
    play.add_argument(
        "--clock", action="store_true", help="publish /clock (rosgraph_msgs/Clock) with the bag time [ns]"
    )
    play.add_argument(
        "--clock-hz", type=positive_float, default=40.0, metavar="HZ", help="/clock rate [Hz] (default: 40)"
    )
    play.add_argument("--topics", nargs="+", metavar="T", help="play only these topics (names in the bag)")
    play.add_argument(
        "--start-offset",
        type=_non_negative_float,
        default=0.0,
        metavar="S",
        help="skip the first S seconds of the bag [s] (default: 0)",
    )
    play.add_argument(
        "--remap",
        nargs="+",
        action="append",
        metavar="OLD:=NEW",
        help="publish topic OLD of the bag as NEW (repeatable)",
    )
    play.add_argument(
        "--qos-depth",
        type=positive_int,
        default=100,
        metavar="N",
        help="keep-last depth of the publishers when the bag records none [messages] (default: 100)",
    )
    play.add_argument(
        "--delay",
        type=_non_negative_float,
        default=0.0,
        metavar="S",
        help="wait this long after creating the publishers before the first message [s] (default: 0)",
    )
    play.add_argument(
        "--wait-for-subscribers",
        type=_non_negative_float,
        default=0.0,
        metavar="S",
        help="first wait up to S seconds until every topic (and /clock with --clock) has a subscriber [s] "
        "(default: 0, no wait)",
    )
    play.add_argument(
        "--ack-timeout",
        type=_non_negative_float,
        default=0.5,
        metavar="S",
        help="at the end, wait up to S seconds for reliable subscribers to acknowledge every message [s] "
        "(default: 0.5)",
    )
    play.add_argument("--json", action="store_true", help="print a JSON summary at the end")
    play.set_defaults(handler=cmd_replay)

    bag = sub.add_parser(
        "bag",
        help="look into, export or repair MCAP bags",
        description="Tools for MCAP bags: info, export (CSV), repair (complete a file cut short).",
    )
    bag.set_defaults(handler=lambda args: (bag.print_help(), 0)[1])
    tools = bag.add_subparsers(title="bag commands", metavar="TOOL")

    info = tools.add_parser(
        "info",
        help="duration, topics, types, counts and rates of a bag",
        description="Summarise a bag like 'ros2 bag info': size, duration [s], start and end, message count, "
        "and per topic its type, count and mean rate [Hz]. A file cut short is summarised up to its last "
        "complete chunk, with a warning.",
    )
    info.add_argument("file", metavar="FILE.mcap")
    info.add_argument(
        "--json",
        action="store_true",
        help="print JSON (times in ns since the epoch of the log clock, rates in Hz)",
    )
    info.set_defaults(handler=cmd_info)

    export = tools.add_parser(
        "export",
        help="one topic's messages as CSV (flattened fields, one row per message)",
        description="Write the messages of one topic as CSV for spreadsheets and pandas: columns "
        "log_time_ns, publish_time_ns [ns], time_s [s since the bag's first message], then every field "
        "flattened with dots (pose.position.x), arrays as name[i]. Decoded from the bag's own schema: the "
        "type need not be installed.",
    )
    export.add_argument("file", metavar="FILE.mcap")
    export.add_argument("--topic", required=True, metavar="T", help="the topic to export")
    export.add_argument("--csv", required=True, metavar="OUT.csv", help="the CSV file to write")
    export.add_argument(
        "--max-array",
        type=positive_int,
        default=64,
        metavar="N",
        help="an array longer than N elements becomes one JSON cell instead of N columns (default: 64)",
    )
    export.add_argument("--json", action="store_true", help="print a JSON summary")
    export.set_defaults(handler=cmd_export)

    rep = tools.add_parser(
        "repair",
        help="complete a bag that was cut short (recorder killed, disk full); update older schemas",
        description="Rewrite an MCAP file that ends without its summary (the recorder was killed) or has "
        "damaged data into a complete file: everything before the first incomplete or damaged record is "
        "kept, and a rosbag2 metadata record, the summary and the footer are written. Schemas written by an "
        "older hooksim (MSG: pkg/msg/Type sections, which Foxglove cannot read) are rewritten in rosbag2's "
        "layout from their own text; every message is kept as it is. In place unless --out.",
    )
    rep.add_argument("file", metavar="FILE.mcap")
    rep.add_argument(
        "--out", metavar="OUT.mcap", help="write the repaired bag here instead of replacing FILE"
    )
    rep.add_argument("--force", action="store_true", help="rewrite even a complete file; overwrite OUT")
    rep.add_argument("--json", action="store_true", help="print a JSON summary")
    rep.set_defaults(handler=cmd_repair)


def main(argv: Sequence[str] | None = None) -> int:
    """``record``, ``replay`` and ``bag`` alone (a faster start for child processes), with the error
    handling of ``hooksim_core.cli.run``."""
    from hooksim_core.cli import run

    parser = Parser(prog="hooksim", description="hooksim's MCAP commands")
    parser.set_defaults(handler=None)
    register(parser.add_subparsers(title="commands", metavar="COMMAND"))
    return run(parser, argv)


if __name__ == "__main__":
    sys.exit(main())
