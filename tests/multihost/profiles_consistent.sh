#!/usr/bin/env bash
# The Fast DDS profiles under deploy/profiles/ differ in transport, discovery and security
# only: every one is well-formed XML and defines the five profiles the services look up,
# and its endpoint QoS is deploy/profiles/endpoints.xml's, the one source
# (deploy/profiles/make-profiles.py --check), so that a run behaves the same on one host, a
# LAN, a discovery server or under security. The check itself must catch a profile edited
# by hand: it is run on a copy with one value changed.
set -euo pipefail
profiles="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../deploy/profiles" && pwd)"
python3 "$profiles/make-profiles.py" --check
python3 - "$profiles" <<'PY'
import sys, pathlib, xml.etree.ElementTree as ET
d = pathlib.Path(sys.argv[1])
ns = "{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}"
endpoints = {"data_writer": ["gyrocosim_data_writer", "gyrocosim_status_writer"],
             "data_reader": ["gyrocosim_data_reader", "gyrocosim_status_reader"]}
for name in ["local.xml", "lan.xml", "discovery-server.xml", "secure.xml", "endpoints.xml"]:
    root = ET.fromstring((d / name).read_text())
    want = dict(endpoints) if name == "endpoints.xml" else dict(endpoints, participant=["gyrocosim_participant"])
    for kind, names in want.items():
        found = {e.get("profile_name") for e in root.iter(ns + kind)}
        for p in names:
            if p not in found:
                sys.exit("FAIL: %s has no %s profile '%s'" % (name, kind, p))
print("PASS: every profile well-formed, with the profiles the services look up")
PY
copy="$(mktemp -d)"
trap 'rm -rf "$copy"' EXIT
cp "$profiles"/*.xml "$profiles/make-profiles.py" "$copy/"
sed -i 's|<heartbeatPeriod>|<heartbeatPeriod><!-- edited -->|' "$copy/lan.xml"
if out="$(python3 "$copy/make-profiles.py" --check 2>&1)"; then
  echo "FAIL: make-profiles.py --check accepted a lan.xml edited by hand" >&2
  exit 1
fi
[[ "$out" == *"lan.xml"* ]] || { echo "FAIL: the check does not name lan.xml: $out" >&2; exit 1; }
python3 "$copy/make-profiles.py" > /dev/null && python3 "$copy/make-profiles.py" --check > /dev/null ||
  { echo "FAIL: make-profiles.py did not restore lan.xml from endpoints.xml" >&2; exit 1; }
echo "PASS: a profile edited by hand is caught and made again from endpoints.xml"
