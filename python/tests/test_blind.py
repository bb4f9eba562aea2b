"""Blind occluder estimation from numpy (thesis 4.5): umbra.blind_estimate and
umbra.blind_reconstruct against computations written out here."""

import numpy as np
import pytest

import umbra


def full_conv(a, x):
    """The full 2D convolution sum_j A[i - j] X[j], directly."""
    out = np.zeros((a.shape[0] + x.shape[0] - 1, a.shape[1] + x.shape[1] - 1))
    for p in range(x.shape[0]):
        for q in range(x.shape[1]):
            out[p : p + a.shape[0], q : q + a.shape[1]] += x[p, q] * a
    return out


def ideal_video(seed=3, m=6, s=9, t=30):
    """Lights switching one at a time: every difference frame is one shifted occluder."""
    rng = np.random.default_rng(seed)
    occ = (rng.random((m, m)) < 0.5).astype(float)
    occ[0, 0] = 1.0
    scene = np.zeros((s, s))
    frames = []
    for _ in range(t):
        i, j = rng.integers(0, s, 2)
        scene[i, j] = 1.0 - scene[i, j]
        frames.append(full_conv(occ, scene))
    return occ, np.array(frames)


def test_the_occluder_of_an_ideal_video_is_recovered_in_every_layout():
    occ, video = ideal_video()
    est, got, info = umbra.blind_estimate(video, iterations=20, seed=1, occluder_size=occ.shape)
    assert est.shape == video.shape[1:]
    assert info["shape"] == list(video.shape[1:])
    # The thresholded window is the occluder up to a shift: trim its zero border and the truth's.
    def trim(a):
        r = np.flatnonzero(a.any(axis=1))
        c = np.flatnonzero(a.any(axis=0))
        return a[r[0] : r[-1] + 1, c[0] : c[-1] + 1]

    assert np.array_equal(trim(got), trim(occ))
    for layout in (np.asfortranarray(video), video[:, ::-1, :][:, ::-1, :], video.astype(np.float32)):
        e2, _, _ = umbra.blind_estimate(layout, iterations=20, seed=1, occluder_size=occ.shape)
        assert np.allclose(e2, est, rtol=1e-6)
    # A transposed video is the video of the transposed occluder.
    et, gt, _ = umbra.blind_estimate(video.transpose(0, 2, 1), iterations=20, seed=1, occluder_size=occ.shape)
    assert np.array_equal(trim(gt), trim(occ.T))


def test_reconstruction_is_the_regularised_inverse_written_out():
    rng = np.random.default_rng(5)
    occ = (rng.random((4, 3)) < 0.6).astype(float)
    scene = rng.random((6, 5, 5))
    video = np.array([full_conv(occ, x) for x in scene]) + 0.01 * rng.standard_normal((6, 8, 7))
    # The frames are 8 x 7, the full convolution of a 5 x 5 scene is 8 x 7: all observed.
    a = np.zeros((56, 25))
    for k in range(25):
        e = np.zeros((5, 5))
        e.flat[k] = 1.0
        a[:, k] = full_conv(occ, e).ravel()
    lam = 0.3
    ymu = (video - video.mean(axis=0)).reshape(6, -1)
    want = np.linalg.solve(a.T @ a + lam * np.eye(25), a.T @ ymu.T).T.reshape(6, 5, 5)
    got, info = umbra.blind_reconstruct(video, occ, 5, lam)
    assert got.shape == (6, 5, 5)
    assert np.max(np.abs(got - want)) < 1e-10
    assert info["residual"] < 1e-12
    got_f, _ = umbra.blind_reconstruct(np.asfortranarray(video), np.asfortranarray(occ), 5, lam)
    assert np.max(np.abs(got_f - want)) < 1e-10


def test_colour_videos_are_reconstructed_per_channel():
    occ, video = ideal_video(t=8)
    colour = np.stack([video, 2.0 * video, -video], axis=-1)
    rec, _ = umbra.blind_reconstruct(colour, occ, 9, 0.5)
    grey, _ = umbra.blind_reconstruct(video, occ, 9, 0.5)
    assert rec.shape == grey.shape + (3,)
    assert np.allclose(rec[..., 1], 2.0 * grey) and np.allclose(rec[..., 2], -grey)


@pytest.mark.parametrize(
    "call, word",
    [
        (lambda v, o: umbra.blind_estimate(v[0]), "shape"),
        (lambda v, o: umbra.blind_estimate(v, iterations=0), "iterations"),
        (lambda v, o: umbra.blind_estimate(v, zeros="none"), "zeros"),
        (lambda v, o: umbra.blind_estimate(v, draws="shuffled"), "draws"),
        (lambda v, o: umbra.blind_estimate(v, iterations=40, draws="without-replacement"), "iterations"),
        (lambda v, o: umbra.blind_estimate(v, occluder_size=(50, 2)), "occluder size"),
        (lambda v, o: umbra.blind_reconstruct(v, o, 9, 0.0), "lambda"),
        (lambda v, o: umbra.blind_reconstruct(v, o, 0, 1.0), "scene_size"),
        (lambda v, o: umbra.blind_reconstruct(v, o[0], 9, 1.0), "occluder"),
        (lambda v, o: umbra.blind_reconstruct(np.where(v > 0, np.nan, v), o, 9, 1.0), "frame"),
    ],
)
def test_bad_arguments_are_refused_by_name(call, word):
    occ, video = ideal_video()
    with pytest.raises(ValueError, match=word):
        call(video, occ)


def test_sizes_and_degenerate_videos_are_refused_by_name():
    occ, video = ideal_video()
    for bad in ("24", b"\x18\x18", {24: 1, 23: 2}, (3, 4, 5)):
        with pytest.raises(ValueError, match="occluder_size"):
            umbra.blind_estimate(video, occluder_size=bad)
    with pytest.raises(ValueError, match="is zero"):
        umbra.blind_estimate(np.ones((6, 5, 5)))
    # Scale does not change the estimate beyond the scale itself, even near the float range.
    e1, _, _ = umbra.blind_estimate(video, iterations=10, seed=2)
    e2, _, _ = umbra.blind_estimate(video * 1e-200, iterations=10, seed=2)
    assert np.allclose(e2 * 1e200, e1, rtol=1e-10)
