"""Contact detection from sampled displacements: onset, persistent rub, loss of contact.

The detector sees only :class:`~ambcontact.control.sensors.Measurement`
samples. Each sample's radius is measured from the sensor-offset estimate
(a slow average of whole-revolution means, which a synchronous orbit or a
rub on the clearance circle leaves at the offset). A sample *touches* when
its radius exceeds ``(1 - margin) c_r``. Per revolution of the key mark the
detector keeps the synchronous components (key frame) of the displacement
and of the AMB force, and the fraction of touching samples.

States and when they change (documented latencies, ``T`` one revolution):

* ``FREE -> TOUCHING`` at the first touching sample (onset; within one
  sample of the rotor reaching ``(1 - margin) c_r``, so it can lead the true
  contact by a little);
* ``TOUCHING -> PERSISTENT`` after ``persist_revs`` consecutive revolutions
  with at least half their samples touching and the synchronous radius
  within ``2 margin c_r`` of the clearance (``persist_revs T`` after onset
  for a rub that starts at once);
* ``TOUCHING or PERSISTENT -> FREE`` after ``free_revs`` revolutions with no
  touching sample (loss declared ``free_revs T`` after the last touch).

False alarms need the noise to carry a contact-free orbit of radius ``r``
past ``(1 - margin) c_r`` on half the samples of ``persist_revs``
revolutions running; for noise well below ``margin c_r - (c_r - r)`` this
does not happen (measured in the tests and README).

>>> import cmath
>>> det = ContactDetector(clearance=0.4e-3)
>>> for k in range(1, 400):  # 5 kHz samples of a rotor riding on the clearance circle
...     t = k / 5000.0
...     state = det.update(Measurement(t, 0.401e-3 * cmath.exp(1j * 1000.0 * t), 0j, 1000.0 * t))
>>> state.name, round(det.persistent_time, 4)  # 8 whole revolutions of 6.3 ms
('PERSISTENT', 0.0504)
"""

from __future__ import annotations

import enum
import math
from collections import deque
from dataclasses import dataclass

from .sensors import Measurement


class ContactState(enum.IntEnum):
    """Detector verdict."""

    FREE = 0
    TOUCHING = 1
    PERSISTENT = 2


@dataclass(frozen=True)
class Revolution:
    """Statistics of one revolution of the key mark (key frame, complex)."""

    t_end: float
    displacement: complex  # synchronous component of the measured displacement (m)
    amb_force: complex  # synchronous component of the AMB force (N)
    touching_fraction: float
    max_radius: float


class ContactDetector:
    """Onset, persistent contact and loss of contact from measurements (see the module notes).

    Parameters
    ----------
    clearance : float
        Radial clearance ``c_r`` (m) of the machine the supervisor knows.
    margin : float
        Touch threshold as a fraction of the clearance below it.
    persist_revs, free_revs : int
        Revolutions to declare persistent contact and loss of contact.
    history : int
        Revolutions of statistics kept.
    """

    def __init__(self, clearance: float, margin: float = 0.02, persist_revs: int = 8,
                 free_revs: int = 3, history: int = 16):
        self.clearance = clearance
        self.threshold = (1.0 - margin) * clearance
        self.sync_threshold = (1.0 - 2.0 * margin) * clearance
        self.persist_revs = persist_revs
        self.free_revs = free_revs
        self.state = ContactState.FREE
        self.revolutions: deque[Revolution] = deque(maxlen=history)
        self.onset_time: float | None = None
        self.persistent_time: float | None = None
        self.loss_time: float | None = None
        self.last_touch: float | None = None
        self.offset = 0j
        self.revolution_count = 0
        self._rev_index: int | None = None
        self._reset_accumulators()
        self._persist_count = 0
        self._free_count = 0

    def _reset_accumulators(self) -> None:
        self._n = 0
        self._touching = 0
        self._sum_z = 0j
        self._sum_w = 0j
        self._sum_f = 0j
        self._max_r = 0.0

    def update(self, m: Measurement, tdb_centre: complex = 0j) -> ContactState:
        """Take one sample; return the state after it.

        ``tdb_centre`` is where the supervisor has moved the TDB (its
        commanded base whirl, fixed frame): radii are measured from it,
        since the clearance circle moves with the TDB.
        """
        rev = math.floor(m.rotor_angle / (2.0 * math.pi))
        if self._rev_index is None:
            self._rev_index = rev
        elif rev != self._rev_index:
            self._close_revolution(m.t)
            self._rev_index = rev
        radius = abs(m.z - self.offset - tdb_centre)
        touching = radius > self.threshold
        phasor = complex(math.cos(m.rotor_angle), -math.sin(m.rotor_angle))
        self._n += 1
        self._touching += touching
        self._sum_z += m.z - tdb_centre
        self._sum_w += m.z * phasor
        self._sum_f += m.amb_force * phasor
        self._max_r = max(self._max_r, radius)
        if touching:
            self.last_touch = m.t
            if self.state is ContactState.FREE:
                self.state = ContactState.TOUCHING
                self.onset_time = m.t
                self._persist_count = self._free_count = 0
        return self.state

    def _close_revolution(self, t: float) -> None:
        if self._n == 0:
            return
        n = self._n
        rev = Revolution(t, self._sum_w / n, self._sum_f / n, self._touching / n, self._max_r)
        self.revolutions.append(rev)
        self.revolution_count += 1
        # the offset follows whole-revolution means slowly (a synchronous orbit averages out)
        self.offset += 0.1 * (self._sum_z / n - self.offset)
        self._reset_accumulators()
        self._judge(rev)

    def _judge(self, rev: Revolution) -> None:
        if self.state is ContactState.FREE:
            return
        if rev.touching_fraction == 0.0:
            self._free_count += 1
            self._persist_count = 0
            if self._free_count >= self.free_revs:
                self.state = ContactState.FREE
                self.loss_time = self.last_touch
            return
        self._free_count = 0
        if rev.touching_fraction >= 0.5 and abs(rev.displacement) >= self.sync_threshold:
            self._persist_count += 1
        else:
            self._persist_count = 0
        if self.state is ContactState.TOUCHING and self._persist_count >= self.persist_revs:
            self.state = ContactState.PERSISTENT
            self.persistent_time = rev.t_end

    def synchronous(self, revs: int = 4) -> tuple[complex, complex] | None:
        """Mean synchronous displacement and AMB force over the last ``revs`` revolutions."""
        if len(self.revolutions) < revs:
            return None
        last = list(self.revolutions)[-revs:]
        return (sum(r.displacement for r in last) / revs, sum(r.amb_force for r in last) / revs)
