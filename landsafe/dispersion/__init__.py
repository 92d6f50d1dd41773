"""landsafe.dispersion: landing dispersion and the HDA Markov model (thesis 8.3, Annex A5).

Modules, named after the thesis's concepts: ``initial_dispersion`` (eq. 8.8), ``hazard_maps``,
``score`` (eq. 8.10, A5 eq. 11), ``adjacency`` (A5 eq. 8), ``decision_probabilities``
(A5 eq. 9-23), ``transition_matrix`` (eq. 8.9, A5 eq. 6-7), ``encounter`` (Fig. 8-14),
``site_dispersion`` (the stage), ``plots``, ``targets``, ``config``. See docs/dispersion.md.
"""
