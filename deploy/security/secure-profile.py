#!/usr/bin/env python3
"""Renders the Fast DDS profile of one secure participant.

    secure-profile.py --base BASE.xml --secure SECURE.xml [--participant NAME]
                      --security-dir DIR --identity NAME [--certificate F ...] [--out FILE]

Takes the <propertiesPolicy> of the participant "gyrocosim_participant" in SECURE.xml
(deploy/profiles/secure.xml), fills its @...@ placeholders with file:// URIs of the identity
NAME under DIR (made by make-certs.sh), and puts it into the participant NAME (default
gyrocosim_participant) of BASE.xml: secure.xml itself or lan.xml.
Everything else of BASE.xml (transports, QoS, comments) is kept as it is. Any file can be
given explicitly instead (the tests give a participant a foreign key or CA that way).
Called by deploy/launch/common.sh (XML has no variables) and by tests/security.
"""
import argparse
import os
import re
import sys
import tempfile
import xml.etree.ElementTree as ET
from xml.sax.saxutils import escape

NS = "{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}"
# placeholder -> (option, file under DIR, with {identity} replaced)
FILES = {
    "IDENTITY_CA": ("identity_ca", "ca/ca.cert.pem"),
    "CERTIFICATE": ("certificate", "{identity}/cert.pem"),
    "PRIVATE_KEY": ("private_key", "{identity}/key.pem"),
    "PERMISSIONS_CA": ("permissions_ca", "ca/ca.cert.pem"),
    "GOVERNANCE": ("governance", "governance.p7s"),
    "PERMISSIONS": ("permissions", "permissions.p7s"),
}


def fail(message):
    print("secure-profile.py: " + message, file=sys.stderr)
    sys.exit(1)


def participant_span(text, name, path):
    """(start, end) of <participant profile_name="name">...</participant> in text."""
    match = re.search(r'<participant\s+profile_name="%s"\s*>' % re.escape(name), text)
    if match is None:
        fail("%s has no participant profile '%s'" % (path, name))
    end = text.find("</participant>", match.end())
    if end < 0:
        fail("%s: participant profile '%s' is not closed" % (path, name))
    return match.start(), end + len("</participant>")


def properties_block(secure_text, path):
    start, end = participant_span(secure_text, "gyrocosim_participant", path)
    block = re.search(r"[ \t]*<propertiesPolicy>.*?</propertiesPolicy>[ \t]*\n", secure_text[start:end], re.S)
    if block is None:
        fail("%s: participant 'gyrocosim_participant' has no <propertiesPolicy>" % path)
    return block.group(0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", required=True)
    parser.add_argument("--secure", required=True)
    parser.add_argument("--participant", default="gyrocosim_participant")
    parser.add_argument("--security-dir")
    parser.add_argument("--identity")
    for option, _ in FILES.values():
        parser.add_argument("--" + option.replace("_", "-"), dest=option)
    parser.add_argument("--out")
    args = parser.parse_args()

    try:
        base = open(args.base, encoding="utf-8").read()
        secure = open(args.secure, encoding="utf-8").read()
    except OSError as e:
        fail(str(e))
    block = properties_block(secure, args.secure)
    for placeholder, (option, default) in FILES.items():
        path = getattr(args, option)
        if path is None:
            if args.security_dir is None or args.identity is None:
                fail("no --%s, and no --security-dir with --identity to find it" % option.replace("_", "-"))
            path = os.path.join(args.security_dir, default.format(identity=args.identity))
        path = os.path.abspath(path)
        if not os.path.isfile(path) or not os.access(path, os.R_OK):
            fail("%s (%s) not found or not readable%s" % (
                path, option, " (make it with deploy/security/make-certs.sh)" if args.security_dir else ""))
        block = block.replace("@%s@" % placeholder, escape("file://" + path))
    left = re.findall(r"@[A-Z_]+@", block)
    if left:
        fail("%s: unknown placeholder(s) %s" % (args.secure, " ".join(sorted(set(left)))))

    start, end = participant_span(base, args.participant, args.base)
    participant = base[start:end]
    if "<propertiesPolicy>" in participant:
        # secure.xml itself: replace its block with the filled one.
        participant = re.sub(r"[ \t]*<propertiesPolicy>.*?</propertiesPolicy>[ \t]*\n", lambda _: block,
                             participant, count=1, flags=re.S)
    else:
        rtps = re.search(r"<rtps>[ \t]*\n", participant)
        if rtps is None:
            fail("%s: participant '%s' has no <rtps>" % (args.base, args.participant))
        participant = participant[:rtps.end()] + block + participant[rtps.end():]
    text = base[:start] + participant + base[end:]
    try:
        root = ET.fromstring(text.encode("utf-8"))
    except ET.ParseError as e:
        fail("the rendered profile is not well-formed XML: %s" % e)
    if root.find(".//%sparticipant[@profile_name='%s']/%srtps/%spropertiesPolicy" % (NS, args.participant, NS, NS)) is None:
        fail("internal error: the rendered participant '%s' has no propertiesPolicy" % args.participant)

    if args.out is None:
        sys.stdout.write(text)
        return
    # Atomically: a service reading the file never sees half of it.
    directory = os.path.dirname(os.path.abspath(args.out))
    handle, tmp = tempfile.mkstemp(dir=directory, prefix=".profile-")
    with os.fdopen(handle, "w", encoding="utf-8") as f:
        f.write(text)
    os.chmod(tmp, 0o644)
    os.replace(tmp, args.out)


if __name__ == "__main__":
    main()
