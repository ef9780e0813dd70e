#!/usr/bin/env python3
"""Writes an NMEA 0183 log from a run's vehicle.csv, the way a ship's GNSS receiver and speed
log would have recorded that motion: every second an RMC (position to 1e-4 minute, SOG to
0.1 kn, COG to 0.1 deg), a VHW (the speed log: speed through the water, here the SOG less a
0.3 kn head current) and a GSV, with the faults of a real serial log: the receiver's first
fixes void (status V), one torn line, one line whose checksum a bit error broke.

    make_nmea.py RUN/vehicle.csv OUT.nmea [--every-s 1] [--start 2026-03-16T10:00:00]

deploy/scenarios/tracks/voyage.nmea was made with
    gyro-sim deploy/scenarios/ship-manoeuvres.yaml --out /tmp/m
    deploy/scenarios/tracks/make_nmea.py /tmp/m/vehicle.csv deploy/scenarios/tracks/voyage.nmea
(no Debian package ships a real recording: see README, "Manoeuvres and recorded tracks")."""
import argparse
import csv
import datetime
import math


def sentence(body):
    sum_ = 0
    for c in body.encode("ascii"):
        sum_ ^= c
    return "$%s*%02X" % (body, sum_)


def ddmm(rad, lat):
    deg = math.degrees(rad)
    a = abs(deg)
    d = int(a)
    m = round((a - d) * 60, 4)
    if m >= 60:
        d, m = d + 1, 0.0
    hemi = ("S" if deg < 0 else "N") if lat else ("W" if deg < 0 else "E")
    return ("%02d%07.4f,%s" if lat else "%03d%07.4f,%s") % (d, m, hemi)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("vehicle_csv")
    p.add_argument("out")
    p.add_argument("--every-s", type=float, default=1.0)
    p.add_argument("--start", default="2026-03-16T10:00:00")
    a = p.parse_args()
    start = datetime.datetime.fromisoformat(a.start).replace(tzinfo=datetime.timezone.utc)
    knot = 1852.0 / 3600.0
    lines = ["# NMEA 0183 log written by deploy/scenarios/tracks/make_nmea.py from a run's vehicle.csv (%d rows)"]
    with open(a.vehicle_csv) as f:
        rows = list(csv.DictReader(f))
    lines[0] = lines[0] % len(rows)
    next_t = 0.0
    n = 0
    for r in rows:
        t = float(r["t"])
        if t + 1e-9 < next_t:
            continue
        next_t += a.every_s
        when = start + datetime.timedelta(seconds=t)
        hms = when.strftime("%H%M%S") + ".00"
        date = when.strftime("%d%m%y")
        sog = float(r["speed"]) / knot
        cog = math.degrees(float(r["course"])) % 360.0
        status, mode = ("V", "N") if n < 3 else ("A", "A")
        rmc = sentence("GPRMC,%s,%s,%s,%s,%.1f,%.1f,%s,,,%s" % (hms, status, ddmm(float(r["lat"]), True),
                                                               ddmm(float(r["lon"]), False), sog, cog, date, mode))
        if n == 100:
            rmc = rmc[:-1] + ("0" if rmc[-1] != "0" else "1")  # a bit error: the checksum fails
        lines.append(rmc)
        vhw = sentence("VWVHW,%.1f,T,,M,%.1f,N,%.1f,K" % (cog, max(0.0, sog - 0.3), max(0.0, sog - 0.3) * 1.852))
        lines.append(vhw[:20] if n == 200 else vhw)  # a torn line
        if n % 10 == 0:
            lines.append(sentence("GPGSV,1,1,04,03,40,111,42,06,21,010,38,13,66,292,45,19,12,200,31"))
        n += 1
    with open(a.out, "w", newline="\r\n") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
