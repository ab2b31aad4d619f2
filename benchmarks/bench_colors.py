"""Benchmark shadekit's colour conversions against colour-science.

1e6 colours each way: RGB -> HSV, HSV -> RGB, RGB -> HLS, HLS -> RGB, against
colour-science's RGB_to_HSV / HSV_to_RGB / RGB_to_HSL / HSL_to_RGB (hue in
[0, 1], HSL order: the inputs are converted before timing so each side gets
its own convention).  Prints the median of several runs and the ratio
colour-science / shadekit (above 1: shadekit faster).  Also times
dominant_wavelength; colour-science's needs scipy and is only timed if scipy
is importable.

Run:  python benchmarks/bench_colors.py [--n 1000000] [--repeat 7]
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import platform
import statistics
import time
import warnings

import numpy as np

from shadekit import colors


def median_time(function, *args, repeat: int) -> float:
    function(*args)  # warm-up
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function(*args)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import colour

    print(f"machine: {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}, numpy {np.__version__}, "
          f"colour-science {colour.__version__}")
    rng = np.random.default_rng(0)
    rgb = rng.random((args.n, 3))
    hsv = colors.rgb_to_hsv(rgb, undefined_hue=0.0)
    hls = colors.rgb_to_hls(rgb, undefined_hue=0.0)
    hsv_unit = hsv / [360, 1, 1]
    hsl_unit = hls[:, [0, 2, 1]] / [360, 1, 1]
    cases = [
        ("RGB -> HSV", colors.rgb_to_hsv, rgb, colour.RGB_to_HSV, rgb),
        ("HSV -> RGB", colors.hsv_to_rgb, hsv, colour.HSV_to_RGB, hsv_unit),
        ("RGB -> HLS", colors.rgb_to_hls, rgb, colour.RGB_to_HSL, rgb),
        ("HLS -> RGB", colors.hls_to_rgb, hls, colour.HSL_to_RGB, hsl_unit),
    ]
    print(f"\n{args.n:.0e} colours, median of {args.repeat} runs")
    print(f"{'conversion':12s} {'shadekit':>10s} {'colour':>10s} {'ratio':>7s}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name, ours, our_input, theirs, their_input in cases:
            t_ours = median_time(ours, our_input, repeat=args.repeat)
            t_theirs = median_time(theirs, their_input, repeat=args.repeat)
            print(f"{name:12s} {t_ours * 1e3:8.1f}ms {t_theirs * 1e3:8.1f}ms {t_theirs / t_ours:6.2f}x")
        # float32 for reference (colour-science computes in float64 by default).
        rgb32 = rgb.astype(np.float32)
        print(f"{'RGB -> HSV f32':12s} {median_time(colors.rgb_to_hsv, rgb32, repeat=args.repeat) * 1e3:8.1f}ms")

    t_dw = median_time(colors.dominant_wavelength, rgb, repeat=max(3, args.repeat // 2))
    print(f"\ndominant_wavelength, {args.n:.0e} colours: {t_dw * 1e3:.1f} ms")
    if importlib.util.find_spec("scipy") is None:
        print("colour-science dominant_wavelength: skipped (needs scipy, not installed)")
    else:  # pragma: no cover - depends on the environment
        n = min(args.n, 10_000)
        xy = colors.rgb_to_xy(rgb[:n])
        cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            t_cs = median_time(colour.dominant_wavelength, xy, [0.3127, 0.3290], cmfs, repeat=3)
        t_ours = median_time(colors.dominant_wavelength, rgb[:n], repeat=3)
        print(f"colour-science dominant_wavelength, {n} colours: {t_cs * 1e3:.1f} ms, "
              f"shadekit {t_ours * 1e3:.2f} ms, ratio {t_cs / t_ours:.0f}x")


if __name__ == "__main__":
    main()
