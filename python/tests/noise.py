"""Comparing two renderers' images within their noise: each renders with several seeds; per
block of pixels, the difference of the two means over its standard error (from the scatter
of the seeds). Used by the comparisons with Mitsuba 3 and by the glTF importer's tests."""
import numpy as np

# The errors come from 8 seeds each (Welch: about 14 degrees of freedom), so z has the tails
# of Student's t, not of a normal: over 48 blocks at a 1e-3 chance of a false alarm (Sidak),
# the bound is t(14) at 1 - 1e-3 / 96, about 5.7.
Z_BOUND = 5.7


def blocks(img, b=8):
    """The means of b x b blocks of an image's grey level (rows and columns past a whole block are left out)."""
    h, w = img.shape[0] // b * b, img.shape[1] // b * b
    g = img.mean(axis=2)[:h, :w]
    return g.reshape(h // b, b, w // b, b).mean(axis=(1, 3)).ravel()


def worst_z(a, b, lit_share=0.9):
    """The largest |difference of means| / standard error over the blocks lit in both (a and
    b: one row of block means per seed), which must be `lit_share` of them at least."""
    ma, mb = a.mean(axis=0), b.mean(axis=0)
    va, vb = a.var(axis=0, ddof=1) / len(a), b.var(axis=0, ddof=1) / len(b)
    lit = (ma > 0) & (mb > 0)
    assert lit.sum() > lit_share * len(ma), "the scene came out dark"
    # (A floor of 1e-5 of the value under the error: a block of sky alone has no noise, and
    # the renderers' rounding of the same constant differs in the last bits.)
    floor = (1e-5 * (ma + mb)) ** 2
    return float(np.max(np.abs(ma - mb)[lit] / np.sqrt(va + vb + floor)[lit]))
