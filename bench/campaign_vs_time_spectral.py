#!/usr/bin/python3
"""Interim check of a running level-2 explicit pitch campaign (bench/level2_explicit_campaign.sh):
the explicit Cm samples so far against the time-spectral solution it started from.

The explicit run starts on time-spectral instance 0 (t = 0). With N = 3 instances the
time-spectral Cm(t) is its first harmonic, Cm = a0 + Cma aA sin(wt) + (Cmq+Cmad) k aA cos(wt)
(paper Eq. 3.4-3.9, the bench's pitch_derivatives inverted), with a0 from instance 0's Cm.
Prints each sample, the time-spectral value and the difference in % of the Cm amplitude.

  bench/campaign_vs_time_spectral.py LOG CMQ_PLUS_CMAD CMA [K AMPLITUDE_DEG MACH SAMPLES_PER_PERIOD]
"""
import math
import re
import sys

log, damping, cma = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
k, amp_deg, mach, spp = (float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6]), int(sys.argv[7])) \
    if len(sys.argv) > 7 else (0.1, 1.0, 1.89, 100)
amp = math.radians(amp_deg)
omega = 2 * k * mach
steps = None
samples = {}
for line in open(log):
    m = re.search(r"explicit step (\d+) of (\d+), t ([\d.]+), coefficient (-?[\d.]+)", line)
    if not m:
        continue
    step, total, value = int(m.group(1)), int(m.group(2)), float(m.group(4))
    steps = total
    per_sample = total // spp
    samples[(step // per_sample) * per_sample] = value  # the last sample taken by that step
if not samples:
    sys.exit("no explicit steps in " + log)
period = 2 * math.pi / omega
dt = period / steps
b1, a1 = damping * k * amp, cma * amp
a0 = samples[0] - b1  # instance 0: Cm(0) = a0 + b1
scale = math.hypot(a1, b1)
worst = 0.0
print("step      t (D/c)    explicit Cm    time-spectral Cm   difference (%% of amplitude %.5f)" % scale)
for step in sorted(samples):
    t = step * dt
    ts = a0 + a1 * math.sin(omega * t) + b1 * math.cos(omega * t)
    d = 100 * (samples[step] - ts) / scale
    worst = max(worst, abs(d))
    print("%6d  %9.5f  %12.8f  %12.8f  %+9.4f" % (step, t, samples[step], ts, d))
print("largest difference %.4f %% of the amplitude over %.1f %% of the period" % (worst, 100 * max(samples) / steps))
