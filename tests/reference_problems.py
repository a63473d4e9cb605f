"""Reference problems across the box (lam, alpha, beta, phase) shared by several tests."""

PANEL = {
    "smooth_slow": (0.01, 0.1, 0.0, 0.0),
    "smooth_mid": (1.0, 0.1, 0.0, 0.0),
    "smooth_fast": (1e4, 0.1, 0.0, 0.0),
    "profile": (0.5, 0.1, 1.0, 0.0),
    "rough_fast": (100.0, 0.1, 1.0, 0.0),
    "phase": (2.0, 0.3, 2.0, 1.3),
    "big_wave": (5.0, 1.0, 10.0, 0.0),
}
