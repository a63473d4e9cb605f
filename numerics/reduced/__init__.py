"""Reduced models, cheaper than the full one, each with its own error estimate.

rigid
    the small-deformation (lam -> infinity) closed form (``model="rigid"``).
homogenised
    the two-scale (alpha -> 0) model solved (``model="homogenised"``; its equations are
    :mod:`softlube.numerics.models.homogenised`).
dry_contact, dry, bracketed_roots
    the exact dry (lam -> 0) contact; the dry model (``model="dry"``); vectorised roots.
auto
    ``model="auto"``: the cheapest model whose estimate meets tol.
"""
