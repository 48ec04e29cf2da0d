"""
Vectorised CDR encoding of the high-rate messages for offline recording.

The offline chain writes hours of 1 kHz data; building and serialising one rclpy message per
sample costs ≈ 25 µs for a JointState, which would dominate the run. Messages whose layout is
fixed for a run (a JointState with constant joint names, a Float64, a Clock) are encoded here a
block at a time with numpy: a template with the constant bytes, then the stamps and doubles
written at their offsets. The layout follows the OMG XCDR1 little-endian rules rclpy uses
(encapsulation ``00 01 00 00``, primitives aligned to their size relative to the end of the
4-byte encapsulation header, strings as ``uint32`` length including the NUL). Padding bytes are
zero. ``test/test_cdr.py`` checks every encoding deserialises with rclpy to the same message.
"""

from __future__ import annotations

import struct
from typing import Sequence

import numpy as np

__all__ = ['JointStateEncoder', 'encode_clock', 'encode_float64', 'split_stamps']

_HDR = b'\x00\x01\x00\x00'


def split_stamps(t_ns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(sec int32, nanosec uint32)`` arrays from integer nanoseconds."""
    t_ns = np.asarray(t_ns, dtype=np.int64)
    sec, nsec = np.divmod(t_ns, 1_000_000_000)
    return sec.astype('<i4'), nsec.astype('<u4')


def _rows(buf: np.ndarray) -> list[bytes]:
    return [r.tobytes() for r in buf]


def encode_float64(values: np.ndarray) -> list[bytes]:
    """CDR of ``std_msgs/Float64`` for every value (12 bytes each)."""
    v = np.ascontiguousarray(values, dtype='<f8')
    buf = np.zeros((v.size, 12), dtype=np.uint8)
    buf[:, :4] = np.frombuffer(_HDR, dtype=np.uint8)
    buf[:, 4:12] = v.view(np.uint8).reshape(-1, 8)
    return _rows(buf)


def encode_clock(t_ns: np.ndarray) -> list[bytes]:
    """CDR of ``rosgraph_msgs/Clock`` for every stamp (12 bytes each)."""
    sec, nsec = split_stamps(t_ns)
    buf = np.zeros((sec.size, 12), dtype=np.uint8)
    buf[:, :4] = np.frombuffer(_HDR, dtype=np.uint8)
    buf[:, 4:8] = sec.view(np.uint8).reshape(-1, 4)
    buf[:, 8:12] = nsec.view(np.uint8).reshape(-1, 4)
    return _rows(buf)


class JointStateEncoder:
    """
    CDR of ``sensor_msgs/JointState`` with fixed joint names and frame id.

    Parameters
    ----------
    names : sequence of str
        Joint names (constant for the run).
    frame_id : str
        Header frame id.
    """

    def __init__(self, names: Sequence[str], frame_id: str = ''):
        self.n = len(names)
        out = bytearray(_HDR)

        def align(k: int) -> None:
            # Alignment is relative to the first byte after the encapsulation header.
            while (len(out) - 4) % k:
                out.append(0)

        def put_string(s: str) -> None:
            align(4)
            data = s.encode() + b'\x00'
            out.extend(struct.pack('<I', len(data)))
            out.extend(data)

        self._stamp_at = len(out)
        out.extend(b'\x00' * 8)
        put_string(frame_id)
        align(4)
        out.extend(struct.pack('<I', self.n))
        for name in names:
            put_string(name)
        self._arrays_at = []
        for _ in range(3):
            align(4)
            out.extend(struct.pack('<I', self.n))
            align(8)  # Fast CDR aligns the element type even for an empty sequence
            self._arrays_at.append(len(out))
            out.extend(b'\x00' * (8 * self.n))
        self.template = np.frombuffer(bytes(out), dtype=np.uint8)
        self.size = len(out)

    def encode(self, t_ns: np.ndarray, position: np.ndarray, velocity: np.ndarray,
               effort: np.ndarray) -> list[bytes]:
        """
        Encode a block of samples.

        Parameters
        ----------
        t_ns : ndarray, shape (m,)
            Header stamps [ns].
        position, velocity, effort : ndarray, shape (m, n)
            Joint values (units per joint, see :mod:`crane_ehs.conversions`).
        """
        sec, nsec = split_stamps(t_ns)
        m = sec.size
        buf = np.tile(self.template, (m, 1))
        s = self._stamp_at
        buf[:, s:s + 4] = sec.view(np.uint8).reshape(m, 4)
        buf[:, s + 4:s + 8] = nsec.view(np.uint8).reshape(m, 4)
        for at, arr in zip(self._arrays_at, (position, velocity, effort)):
            a = np.ascontiguousarray(arr, dtype='<f8').reshape(m, self.n)
            buf[:, at:at + 8 * self.n] = a.view(np.uint8).reshape(m, 8 * self.n)
        return _rows(buf)
