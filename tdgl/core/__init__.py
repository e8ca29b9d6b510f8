"""The core layer: the TDGL equations as py-pde PDEs and the spectral solver that advances them.

``base``, ``layering``, ``hybrid`` (equations; ``timespan`` checks their span and step) →
``operators`` (stencils, Fourier symbols) → ``transforms`` (the FFT backend) → ``spectral``
(Fourier-space problem) → ``phi_functions``, ``kernels`` → ``stepping`` (the stepper contract,
the one step-size controller, the registered schemes ``etdrk4``, ``etd35``, ``dop853``,
``lawson8``) → ``solver`` (the py-pde adapter, ``"spectral"``); ``wellposedness`` owns the
decision when a hybrid run may start and drop its ξ-terms; ``errors`` the outcomes.
Imports nothing from :mod:`tdgl.analysis` or :mod:`granular_tdgl`.
"""
