"""Write a generated hull (:class:`~rollyaw_ros.strip.hullform.HullForm`) as a ``rollyaw_hull/1`` file that
:func:`~rollyaw_ros.io.hull_file.load_hull` reads back to the same sections, number for number (``rollyaw
vessel --hull-out``; then ``rollyaw strip`` or ``rollyaw bem`` can run on it). Lengths in m, SI.

Stations are written as what they were built from: a Lewis form as ``lewis: {beam, draught,
area_coefficient}`` (the reader rebuilds it with the same function), a bilge or transom section as its sampled
``offsets``, a zero-area end as ``thin: {draught}``; every float with all its digits.
"""
from __future__ import annotations

import os
from pathlib import Path

import yaml

from .hull_file import FORMAT


def hull_document(form: object, rho: float | None = None, g: float | None = None,
                  mass_properties: dict[str, float] | None = None) -> dict[str, object]:
    """The ``rollyaw_hull/1`` mapping of a generated hull form.

    Parameters
    ----------
    form : HullForm
        A :class:`~rollyaw_ros.strip.hullform.HullForm` (typed ``object`` here: io is below strip).
    rho : float, optional
        Water density, kg/m^3.
    g : float, optional
        Acceleration of gravity, m/s^2.
    mass_properties : dict, optional
        {kg, r44, r66, i46}: KG and radii of gyration in m, I46 in kg m^2.

    Returns
    -------
    dict
        The document, every float with all its digits.
    """
    sections = []
    for st, sec in zip(form.stations, form.hull.sections):
        if st.kind == 'thin':
            sections.append({'x': float(st.x), 'thin': {'draught': float(st.draught)}})
        elif st.kind == 'lewis':
            sections.append({'x': float(st.x), 'lewis': {'beam': float(st.beam), 'draught': float(st.draught),
                                                          'area_coefficient': float(st.sigma)}})
        else:
            sections.append({'x': float(st.x), 'offsets': [[float(a), float(b)] for a, b in zip(sec.y, sec.z)]})
    doc = {'format': FORMAT, 'name': form.hull.name, 'provenance': form.hull.provenance}
    if rho is not None:
        doc['rho'] = float(rho)
    if g is not None:
        doc['g'] = float(g)
    if form.hull.fore_aft_symmetric:
        doc['fore_aft_symmetric'] = True
    if mass_properties:
        doc['mass_properties'] = {k: float(v) for k, v in mass_properties.items()}
    doc['sections'] = sections
    return doc


def write_hull(form: object, path: str | os.PathLike, header: str = '', **kwargs: object) -> Path:
    """Write :func:`hull_document` to ``path``.

    Parameters
    ----------
    form : HullForm
        The generated hull form.
    path : str or os.PathLike
        The file to write.
    header : str
        Comment lines written first (``#``).
    **kwargs : object
        ``rho``, ``g``, ``mass_properties`` of :func:`hull_document`.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    doc = hull_document(form, **kwargs)
    lines = [f'# {line}'.rstrip() for line in header.splitlines()] if header else []
    lines.append('# rollyaw_ros hull file (format rollyaw_hull/1); lengths in m, rho in kg/m^3, I46 in kg m^2.')
    text = '\n'.join(lines) + '\n' + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=120)
    Path(path).write_text(text)
    return Path(path)
