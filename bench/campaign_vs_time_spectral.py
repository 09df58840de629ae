#!/usr/bin/python3
"""Interim check of a running level-2 explicit pitch campaign (bench/level2_explicit_campaign.sh):
the explicit Cm samples so far against the time-spectral solution it started from.

The explicit run starts on time-spectral instance 0 (t = 0). With N = 3 instances the
time-spectral Cm(t) is its first harmonic, Cm = a0 + Cma aA sin(wt) + (Cmq+Cmad) k aA cos(wt)
(paper Eq. 3.4-3.9, the bench's pitch_derivatives inverted), with a0 from instance 0's Cm.
Prints each sample, the time-spectral value and the difference in % of the Cm amplitude.
Then the explicit samples' own derivatives: a least-squares fit of a0 + a sin(wt) + b cos(wt)
to the samples so far (a window of the period, not the whole period the bench's Fourier
coefficients need), and how far an error of 0.01 % of the amplitude in every sample could
move them (the sum of the fit's weights): the window's explicit estimate of the derivatives
before the run has finished.

  bench/campaign_vs_time_spectral.py LOG CMQ_PLUS_CMAD CMA [K AMPLITUDE_DEG MACH SAMPLES_PER_PERIOD]
"""
import math
import re
import sys

import numpy

log, damping, cma = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
k, amp_deg, mach, spp = (float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6]), int(sys.argv[7])) \
    if len(sys.argv) > 7 else (0.1, 1.0, 1.89, 100)
amp = math.radians(amp_deg)
omega = 2 * k * mach
period = 2 * math.pi / omega
records = []  # (step, t, value) of every progress line
for line in open(log):
    m = re.search(r"explicit step (\d+) of (\d+), t ([\d.]+), coefficient (-?[\d.]+)", line)
    if m:
        records.append((int(m.group(1)), float(m.group(3)), float(m.group(4))))
if not records:
    sys.exit("no explicit steps in " + log)
# The steps per sample from the time step (t / step): the progress lines' "of N" is the run's
# length, one period only when the run was not cut short (--explicit-max-steps).
last_step, last_t, _ = max(records)
per_sample = round(period * last_step / (last_t * spp))
steps = per_sample * spp  # per period
samples = {}
for step, _, value in records:
    samples[(step // per_sample) * per_sample] = value  # the last sample taken by that step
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

steps_sorted = sorted(samples)
if len(steps_sorted) < 4:
    sys.exit("window fit: %d samples, at least 4 needed" % len(steps_sorted))
theta = omega * dt * numpy.array(steps_sorted)
design = numpy.column_stack([numpy.ones_like(theta), numpy.sin(theta), numpy.cos(theta)])
values = numpy.array([samples[step] for step in steps_sorted])
weights = numpy.linalg.pinv(design)  # coefficients = weights @ values
fit_a0, fit_a, fit_b = weights @ values
fit_damping, fit_cma = fit_b / (k * amp), fit_a / amp
unit_error = 1e-4 * scale  # 0.01 % of the amplitude in every sample
print("window fit of the explicit samples (%d, %.1f %% of the period): Cmq+Cmad %.4f, Cma %.4f, mean %.3e"
      % (len(steps_sorted), 100 * max(samples) / steps, fit_damping, fit_cma, fit_a0))
print("  time-spectral minus window fit: Cmq+Cmad %+.3f %%, Cma %+.3f %%"
      % (100 * (damping - fit_damping) / abs(fit_damping), 100 * (cma - fit_cma) / abs(fit_cma)))
print("  an error of 0.01 %% of the amplitude in every sample moves the fit by at most: Cmq+Cmad %.3f %%, Cma %.3f %%"
      % (100 * unit_error * numpy.abs(weights[2]).sum() / (k * amp) / abs(fit_damping),
         100 * unit_error * numpy.abs(weights[1]).sum() / amp / abs(fit_cma)))
