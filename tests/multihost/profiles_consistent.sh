#!/usr/bin/env bash
# The Fast DDS profiles under deploy/profiles/ differ in transport, discovery and security
# only: every one is well-formed XML, defines the five profiles the services look up, and
# has the same endpoint QoS text (from the "Data topics" comment on) as local.xml, so that
# a run behaves the same on one host, a LAN, a discovery server or under security.
set -euo pipefail
profiles="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../deploy/profiles" && pwd)"
python3 - "$profiles" <<'PY'
import sys, pathlib, xml.etree.ElementTree as ET
d = pathlib.Path(sys.argv[1])
ns = "{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}"
want = {"participant": ["gyrocosim_participant"],
        "data_writer": ["gyrocosim_data_writer", "gyrocosim_status_writer"],
        "data_reader": ["gyrocosim_data_reader", "gyrocosim_status_reader"]}
def qos(text, name):
    i = text.find("<!-- Data topics")
    if i < 0:
        sys.exit("FAIL: %s has no '<!-- Data topics' section" % name)
    return text[i:]
reference = qos((d / "local.xml").read_text(), "local.xml")
names = ["local.xml", "lan.xml", "discovery-server.xml", "secure.xml"]
for name in names:
    text = (d / name).read_text()
    root = ET.fromstring(text)
    for kind, profiles in want.items():
        found = {e.get("profile_name") for e in root.iter(ns + kind)}
        for p in profiles:
            if p not in found:
                sys.exit("FAIL: %s has no %s profile '%s'" % (name, kind, p))
    if qos(text, name) != reference:
        sys.exit("FAIL: the endpoint QoS of %s differs from local.xml (from '<!-- Data topics' on)" % name)
print("PASS: %s: same endpoint QoS, all profiles present" % ", ".join(names))
PY
