#!/usr/bin/env python3
"""Sums the RTPS census files of a run (FLIP_DDS_CENSUS=DIR, docs/dds.md "Start-up at 120 agents").

usage: tools/dds_census.py DIR    prints datagrams sent and received, per submessage kind and
                                  endpoint family, and thousands sent per 5 s bucket
"""
import collections
import glob
import json
import sys


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    files = sorted(glob.glob(argv[1] + "/census-*.json"))
    if not files:
        print(f"dds_census: no census-*.json in {argv[1]}", file=sys.stderr)
        return 1
    sent, received, per_bucket = collections.Counter(), collections.Counter(), collections.Counter()
    datagrams_sent = datagrams_received = 0
    for name in files:
        with open(name) as f:
            census = json.load(f)
        for i, bucket in enumerate(census["buckets"]):
            datagrams_sent += bucket["datagrams_sent"]
            datagrams_received += bucket["datagrams_received"]
            per_bucket[i] += bucket["datagrams_sent"]
            sent.update(bucket["sent"])
            received.update(bucket["received"])
    print(f"{len(files)} participants: datagrams sent {datagrams_sent}, received {datagrams_received}")
    for key, count in sent.most_common():
        print(f"{key:28s} sent {count:10d} received {received[key]:10d}")
    last = max((i for i, n in per_bucket.items() if n), default=0)
    print("thousands sent per 5 s:", [per_bucket[i] // 1000 for i in range(last + 1)])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
