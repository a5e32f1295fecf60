"""The sampler against a pure-Python transcription of its documented algorithm.

Bit-identical results prove that a seed gives the same scene wherever the arithmetic is IEEE
double and 64-bit integer, which is what "the same scene on every machine" rests on.
"""

import math

import brachiate

M64 = (1 << 64) - 1


def splitmix64(state):
    state = (state + 0x9E3779B97F4A7C15) & M64
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
    return state, z ^ (z >> 31)


def unit(state):
    state, x = splitmix64(state)
    return state, (x >> 11) * 2.0**-53


def reference_sample(box_min, box_max, cell_size, empty, jitter, seed):
    # std::round rounds halves away from zero; for positive values that is floor(x + 0.5).
    n = [int(max(1.0, math.floor((hi - lo) / cell_size + 0.5))) for lo, hi in zip(box_min, box_max)]
    cell = [(hi - lo) / k for lo, hi, k in zip(box_min, box_max, n)]
    total = n[0] * n[1] * n[2]
    out = []
    c = 0
    for iz in range(n[2]):
        for iy in range(n[1]):
            for ix in range(n[0]):
                state = (seed * 0xD1B54A32D192ED03 + c * 0x8CB92BA72F3D8DD7) & M64
                state, _ = splitmix64(state)
                first, last = c == 0, c + 1 == total
                state, u = unit(state)
                if not first and not last and u < empty:
                    c += 1
                    continue
                if first:
                    p = tuple(box_min)
                elif last:
                    p = tuple(box_max)
                else:
                    p = []
                    for k, idx in enumerate((ix, iy, iz)):
                        centre = box_min[k] + (idx + 0.5) * cell[k]
                        state, r = unit(state)
                        p.append(centre + jitter * 0.5 * cell[k] * (2.0 * r - 1.0))
                    p = tuple(p)
                out.append(p)
                c += 1
    return out


def test_sampler_matches_reference_bit_for_bit():
    for seed, empty, jitter in [(1, 0.0, 1.0), (99, 0.3, 0.7), (2**40 + 3, 0.5, 1.0)]:
        args = dict(box_min=(-1.0, 0.5, 2.0), box_max=(6.3, 3.1, 4.4), cell_size=0.8)
        scene = brachiate.sample_scene(**args, empty_probability=empty, jitter=jitter, seed=seed)
        ref = reference_sample(args["box_min"], args["box_max"], args["cell_size"], empty, jitter, seed)
        assert len(scene) == len(ref)
        for h, p in zip(scene.handholds, ref):
            assert h.position == p  # exact, not approximate
        assert list(scene.ids) == list(range(len(ref)))
