#!/usr/bin/env python3
"""Writes the endpoint QoS of deploy/profiles/endpoints.xml (its one source) into every
deployment profile (local.xml, lan.xml, discovery-server.xml, secure.xml), from the
'<!-- Data topics' comment to '</profiles>'. --check changes nothing and fails, naming
the file, if one of them differs (tests/multihost/profiles_consistent.sh)."""
import argparse
import pathlib
import sys

PROFILES = ["local.xml", "lan.xml", "discovery-server.xml", "secure.xml"]
START = "    <!-- Data topics"
END = "  </profiles>"


def section(text, name):
    i, j = text.find(START), text.find(END)
    if i < 0 or j < i:
        sys.exit(f"make-profiles.py: {name} has no endpoint section ('{START.strip()}' ... '{END.strip()}')")
    return i, j


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--check", action="store_true", help="only check that every profile is up to date")
    args = parser.parse_args()
    here = pathlib.Path(__file__).resolve().parent
    source = (here / "endpoints.xml").read_text()
    i, j = section(source, "endpoints.xml")
    endpoints = source[i:j]
    stale = []
    for name in PROFILES:
        path = here / name
        text = path.read_text()
        a, b = section(text, name)
        made = text[:a] + endpoints + text[b:]
        if made != text:
            stale.append(name)
            if not args.check:
                path.write_text(made)
    if args.check and stale:
        sys.exit("FAIL: the endpoint QoS of " + ", ".join(stale) + " differs from deploy/profiles/endpoints.xml:"
                 " run deploy/profiles/make-profiles.py")
    print(("checked: " if args.check else "made: ") + ", ".join(PROFILES) + " from endpoints.xml")


if __name__ == "__main__":
    main()
