"""``prosim fit``: a new subject from real walking data (the paper's eq. 8, Table I and Fig. 3).

Modules, in the order the data flow through them:

- :mod:`~prosim.analysis.fit.readers`: one reader per format (prosim's sagittal CSV, C3D, OpenSim TRC)
  behind one interface, :class:`~prosim.analysis.fit.readers.Recording`;
- :mod:`~prosim.analysis.fit.trial`: landmarks, sagittal axes, metres, gaps, treadmill belt;
- :mod:`~prosim.analysis.fit.events`: heel strikes from the file or the markers (Zeni et al. 2008), checked;
- :mod:`~prosim.analysis.fit.kinematics`: low-pass filter, the four behaviours per step in the model's
  conventions, their average, the segment lengths;
- :mod:`~prosim.analysis.fit.fitting`: least squares of each form, COR, the choice of form;
- :mod:`~prosim.analysis.fit.anthropometrics`: segment masses (Winter's fractions);
- :mod:`~prosim.analysis.fit.options`: :class:`FitOptions`, everything ``prosim fit`` can be told;
- :mod:`~prosim.analysis.fit.pipeline` (:func:`fit_data`) and :mod:`~prosim.analysis.fit.output`
  (:func:`write_fit`: ``subject.yaml`` and ``fit.json``).
"""

from prosim.analysis.fit.anthropometrics import parse_segment_masses
from prosim.analysis.fit.options import FitOptions
from prosim.analysis.fit.output import fit_document, subject_document, write_fit
from prosim.analysis.fit.pipeline import FitResult, fit_data, parse_forms
from prosim.analysis.fit.trial import parse_marker_map

__all__ = [
    "FitOptions",
    "FitResult",
    "fit_data",
    "fit_document",
    "parse_forms",
    "parse_marker_map",
    "parse_segment_masses",
    "subject_document",
    "write_fit",
]
