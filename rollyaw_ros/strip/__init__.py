"""Strip theory (issue 7): the roll-yaw coefficient database of a hull from its sections.

Salvesen-Tuck-Faltinsen (1970) strip integration, SPEC section 3, of 2-D sectional sway/roll coefficients
from Frank's (1967) close-fit source method (:mod:`.frank`, with the free-surface Green function of
:mod:`.green`) or from Lewis forms by the Ursell-Tasai multipole method (:mod:`.lewis`). Hull input and
hydrostatics in :mod:`~rollyaw_ros.core.hull`, the integration to a :class:`~rollyaw_ros.core.vessel.Vessel`
in :mod:`.integrate`, viscous roll damping in :mod:`.roll_damping` (Ikeda's estimates in
:mod:`~rollyaw_ros.core.viscous_estimates`). Method and formats: ``docs/strip_theory.md``.
"""
