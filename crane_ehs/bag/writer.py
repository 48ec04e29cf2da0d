"""
:class:`BagWriter`: record a rosbag2 bag directory (``metadata.yaml`` + ``<name>_0.mcap``).

The file is what ``ros2 bag record -s mcap`` writes in ROS 2 Jazzy:

- MCAP header with profile ``ros2``;
- one Schema per message type, encoding ``ros2msg``, holding the full definition with its
  dependencies (:mod:`crane_ehs.bag.definitions`);
- one Channel per topic, message encoding ``cdr``, with channel metadata
  ``offered_qos_profiles`` (YAML string, :mod:`crane_ehs.bag.qos`) and ``topic_type_hash``
  (``RIHS01_...``);
- Messages whose data is CDR as rclpy serializes it, ``log_time`` the graph's clock (sim time
  in our runs) and ``publish_time`` the sender's stamp when known;
- chunks (zstd, lz4 or uncompressed) with message indexes, a summary with chunk indexes,
  Statistics and summary offsets (the ``mcap`` writer does these);
- a ``rosbag2`` metadata record with ``serialized_metadata`` (the bag's metadata, as rosbag2's
  ``update_metadata`` writes at close) and ``ROS_DISTRO`` (as earlier rosbag2 versions wrote;
  rosbag2's reader accepts both keys).

Where it differs from ``ros2 bag record`` (deliberately, none of it affects readers): chunks
are zstd-compressed with CRCs by default (rosbag2's default is uncompressed without chunk CRCs;
its ``zstd_fast`` preset is close to ours); the header's library string names crane_ehs and the
mcap Python writer; message ``sequence`` is 0; an empty bag stores ``starting_time`` 0.

Beyond rosbag2, every bag says how it was made: ``custom_data`` (in ``metadata.yaml`` and the
``rosbag2`` record) always carries ``crane_ehs.version``, plus whatever the caller passes, and
the caller's ``metadata`` mapping becomes extra MCAP metadata records written at the start of
the file, so even an interrupted recording keeps them.

A bag whose run did not end normally says so: :meth:`BagWriter.set_status` stores
``crane_ehs.status`` (``interrupted`` or ``failed``) and ``crane_ehs.status_reason`` in
``custom_data``, and an exception leaving a ``with BagWriter(...)`` block marks the bag
``failed`` with the exception's message before closing it. A bag without the key ended
normally.

Interruption
------------
A chunk covers at most ``chunk_interval_s`` of log time: it is closed and handed to the
operating system when a message arrives past that span, when it reaches ``chunk_size_bytes``,
and on :meth:`BagWriter.flush` (the recorder node also calls it on a wall-clock timer, so a
quiet topic or a stalled sim clock does not hold data back).
``metadata.yaml`` is written when the bag is opened and rewritten (atomically) after every
flushed chunk and at close, so it always describes the data that is safely in the file. If the
process is killed, at most the open chunk is lost; :class:`~crane_ehs.bag.BagReader` reads the
unfinished file's complete chunks and warns. ``close()`` finalizes the summary and footer; it
is also registered with :mod:`atexit`, and the recorder node calls it on SIGINT/SIGTERM.

An exception raised inside :meth:`BagWriter.write` (a ``KeyboardInterrupt`` from a signal
landing mid-write) can leave the open chunk torn; ``close()`` then leaves the file unfinished, as
a crash would, instead of finishing it with damaged data. Signal handlers should rather set a
flag and stop between writes -- which is what rclpy's handlers do for the recorder node.

Log time must be non-decreasing within the file (readers and ``ros2 bag play`` assume log-time
order). With ``time_order='clamp'`` (default) a message stamped earlier than its predecessor is
written at the predecessor's log time and counted in :attr:`BagWriter.clamped_count`; with
``'reject'`` it is dropped and counted in :attr:`BagWriter.rejected_count`.
"""

from __future__ import annotations

import atexit
from collections.abc import Iterable, Mapping, Sequence
import importlib.metadata
from pathlib import Path
import shutil
import struct
from typing import Any
import warnings
import weakref

from . import qos as _qos
from .definitions import message_definition, split_type
from .errors import BagError
from .metadata import ROS_DISTRO, bag_info, serialize, write_metadata

__all__ = ['STATUS_KEY', 'STATUS_REASON_KEY', 'BagWriter']

#: ``custom_data`` keys of a run that did not end normally (see :meth:`BagWriter.set_status`).
STATUS_KEY = 'crane_ehs.status'
STATUS_REASON_KEY = 'crane_ehs.status_reason'
_STATUSES = ('interrupted', 'failed')

_COMPRESSIONS = ('zstd', 'lz4', 'none')
_TIME_ORDERS = ('clamp', 'reject')
# Per-message record overhead inside a chunk (opcode, length, channel, sequence, two times) plus
# its message-index entry; only used to decide when a chunk is full.
_MESSAGE_OVERHEAD = 1 + 8 + 2 + 4 + 8 + 8 + 16
# A Message record's head: opcode, record length, channel, sequence, log time, publish time.
_RECORD_HEAD = struct.Struct('<BQHIQQ').pack


def _package_version() -> str:
    from crane_ehs import __version__

    return __version__


def _mcap_version() -> str:
    try:
        return importlib.metadata.version('mcap')
    except importlib.metadata.PackageNotFoundError:
        return 'unknown'


def _check_str_map(name: str, value: Mapping[str, Any] | None) -> dict[str, str]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        msg = f'{name} must be a mapping of str to str, got {type(value).__name__}'
        raise ValueError(msg)  # noqa: TRY004 - bad input is a ValueError in this project
    out = {}
    for k, v in value.items():
        if not isinstance(k, str) or not isinstance(v, str):
            msg = f'{name}[{k!r}] = {v!r}: keys and values must be str'
            raise ValueError(msg)  # noqa: TRY004
        out[k] = v
    return out


def fast_path_verified(mcap_version: str | None = None) -> bool:
    """
    Whether ``mcap_version`` (default: the installed one) lies in the range this package
    pins in its install requirements -- the versions the fast message path was verified
    against. The range is read from the installed distribution's metadata, so setup.py is
    its only source.
    """
    from packaging.requirements import InvalidRequirement, Requirement
    from packaging.version import InvalidVersion

    try:
        requires = importlib.metadata.requires('crane_ehs') or []
        if mcap_version is None:
            mcap_version = importlib.metadata.version('mcap')
    except importlib.metadata.PackageNotFoundError:
        return False
    for line in requires:
        try:
            req = Requirement(line)
        except InvalidRequirement:
            continue
        if req.name == 'mcap' and req.marker is None:
            try:
                return req.specifier.contains(mcap_version, prereleases=True)
            except InvalidVersion:
                return False
    return False


def _fast_writer_class() -> type:
    """
    ``mcap.writer.Writer`` with a cheaper ``add_message``, or the plain class.

    The library's ``add_message`` builds a ``Message`` record object and writes it field by
    field into the open chunk (≈ 5 µs a message, the larger part of recording a graph
    message). The subclass appends the same bytes with one ``struct.pack`` and does the same
    index and statistics bookkeeping, so the file is byte-for-byte what the library writes
    (a test compares the two). It relies on the library's private chunk state, so it is only
    used with the ``mcap`` versions it was verified against (:func:`fast_path_verified`) and
    when that state is there; otherwise the plain writer (the public API) is used.
    """
    import array
    import struct
    import sys
    import zlib

    from mcap._chunk_builder import ChunkBuilder
    from mcap.opcode import Opcode
    from mcap.records import Chunk, ChunkIndex, MessageIndex
    import mcap.writer as mw

    if not fast_path_verified():
        return mw.Writer
    probe = mw.Writer.__new__(mw.Writer)
    try:
        mw.Writer.__init__(probe, _NullStream())
        cb = probe._Writer__chunk_builder  # noqa: SLF001
        stats = probe._Writer__statistics  # noqa: SLF001
        usable = (isinstance(cb, ChunkBuilder) and hasattr(cb.record_writer, '_buffer')
                  and isinstance(probe._Writer__chunk_size, int)  # noqa: SLF001
                  and hasattr(mw.Writer, '_Writer__finalize_chunk')
                  and all(hasattr(probe, f'_Writer__{a}') for a in (
                      'compression', 'enable_crcs', 'flush', 'stream', 'record_builder',
                      'index_types', 'chunk_indices'))
                  and hasattr(stats, 'chunk_count')
                  and all(hasattr(cb, a) for a in ('message_indices', 'message_start_time',
                                                   'message_end_time', 'num_messages'))
                  and all(hasattr(stats, a) for a in ('message_count', 'message_start_time',
                                                      'message_end_time',
                                                      'channel_message_counts')))
    except (AttributeError, TypeError):
        usable = False
    if not usable:
        return mw.Writer
    # opcode, record length, channel id, sequence, log time, publish time; then the data
    head = struct.Struct('<BQHIQQ').pack
    opcode = int(Opcode.MESSAGE)
    fields = 2 + 4 + 8 + 8
    index_head = struct.Struct('<HI').pack
    swap = sys.byteorder != 'little'

    class PackedIndex(MessageIndex):
        """
        A chunk's message index for one channel, kept as a flat ``array('Q')`` of
        (log time, offset) pairs and written in one piece: the library writes each pair
        with two ``struct.pack`` calls (≈ 3 ms per 5000-message chunk).
        """

        def write(self, stream) -> None:
            pairs = self.records
            if swap:
                pairs = array.array('Q', pairs)
                pairs.byteswap()
            stream.start_record(Opcode.MESSAGE_INDEX)
            stream.write(index_head(self.channel_id, len(pairs) * 8))
            stream.write(pairs.tobytes())
            stream.finish_record()

    class FastWriter(mw.Writer):
        #: zstd level of the chunks; ``None``: the library's (``zstandard.compress``, 3).
        zstd_level: int | None = None

        def _Writer__finalize_chunk(self) -> None:  # noqa: N802 - the library's method
            # The library's __finalize_chunk with the compression level as a setting: it calls
            # zstandard.compress(data), which is ZstdCompressor(level=3).compress(data).
            if self.zstd_level is None or self._Writer__compression != mw.CompressionType.ZSTD:
                super()._Writer__finalize_chunk()
                return
            cb = self._Writer__chunk_builder
            if not cb or cb.num_messages == 0:
                return
            self._Writer__statistics.chunk_count += 1
            import zstandard

            chunk_data = cb.end()
            compressed = zstandard.ZstdCompressor(level=self.zstd_level).compress(chunk_data)
            chunk = Chunk(
                compression='zstd', data=compressed,
                message_start_time=cb.message_start_time, message_end_time=cb.message_end_time,
                uncompressed_crc=zlib.crc32(chunk_data) if self._Writer__enable_crcs else 0,
                uncompressed_size=len(chunk_data))
            rb = self._Writer__record_builder
            self._Writer__flush()
            chunk_start_offset = self._Writer__stream.tell()
            chunk.write(rb)
            chunk_index = ChunkIndex(
                message_start_time=chunk.message_start_time,
                message_end_time=chunk.message_end_time, chunk_start_offset=chunk_start_offset,
                chunk_length=rb.count, message_index_offsets={}, message_index_length=0,
                compression=chunk.compression, compressed_size=len(compressed),
                uncompressed_size=chunk.uncompressed_size)
            self._Writer__flush()
            index_start = self._Writer__stream.tell()
            if self._Writer__index_types & mw.IndexType.MESSAGE:
                for cid, index in cb.message_indices.items():
                    chunk_index.message_index_offsets[cid] = index_start + rb.count
                    index.write(rb)
            chunk_index.message_index_length = rb.count
            self._Writer__flush()
            self._Writer__chunk_indices.append(chunk_index)
            cb.reset()

        def add_message(self, channel_id: int, log_time: int, data: bytes,
                        publish_time: int, sequence: int = 0) -> None:
            cb = self._Writer__chunk_builder
            if cb is None:
                super().add_message(channel_id, log_time, data, publish_time, sequence)
                return
            st = self._Writer__statistics
            if st.message_count == 0 or log_time < st.message_start_time:
                st.message_start_time = log_time
            if log_time > st.message_end_time:
                st.message_end_time = log_time
            st.channel_message_counts[channel_id] += 1
            st.message_count += 1
            if cb.num_messages == 0 or log_time < cb.message_start_time:
                cb.message_start_time = log_time
            if log_time > cb.message_end_time:
                cb.message_end_time = log_time
            index = cb.message_indices.get(channel_id)
            if index is None:
                index = cb.message_indices[channel_id] = PackedIndex(
                    channel_id=channel_id, records=array.array('Q'))
            buf = cb.record_writer._buffer
            offset = buf.tell()
            index.records.extend((log_time, offset))
            cb.num_messages += 1
            buf.write(head(opcode, fields + len(data), channel_id, sequence, log_time,
                           publish_time))
            buf.write(data)
            if buf.tell() > self._Writer__chunk_size:
                self._Writer__finalize_chunk()

        def add_records(self, records, starts, channel_ids, log_times, first_seen) -> None:
            """
            Append ready-made Message records (``records``: their bytes back to back) to the
            open chunk with the bookkeeping :meth:`add_message` does for each.

            ``starts``, ``channel_ids`` and ``log_times`` (int arrays, one entry a message)
            give each record's offset in ``records``, its channel and its log time (which
            never decrease); ``first_seen`` lists the channels in the order they first occur.
            """
            import numpy as np

            cb = self._Writer__chunk_builder
            st = self._Writer__statistics
            n = len(log_times)
            t_first, t_last = int(log_times[0]), int(log_times[-1])
            if st.message_count == 0 or t_first < st.message_start_time:
                st.message_start_time = t_first
            if t_last > st.message_end_time:
                st.message_end_time = t_last
            st.message_count += n
            if cb.num_messages == 0 or t_first < cb.message_start_time:
                cb.message_start_time = t_first
            if t_last > cb.message_end_time:
                cb.message_end_time = t_last
            cb.num_messages += n
            buf = cb.record_writer._buffer
            base = buf.tell()
            for cid in first_seen:
                mine = channel_ids == cid
                st.channel_message_counts[cid] += int(np.count_nonzero(mine))
                index = cb.message_indices.get(cid)
                if index is None:
                    index = cb.message_indices[cid] = PackedIndex(
                        channel_id=cid, records=array.array('Q'))
                pairs = np.empty((int(np.count_nonzero(mine)), 2), dtype=np.uint64)
                pairs[:, 0] = log_times[mine]
                pairs[:, 1] = starts[mine] + base
                index.records.frombytes(pairs.tobytes())
            buf.write(records)

    return FastWriter


class _NullStream:
    """Write-only stream that discards (for probing the ``mcap`` writer's internals)."""

    def write(self, data: bytes) -> int:
        return len(data)

    def tell(self) -> int:
        return 0

    def flush(self) -> None:
        pass


_WRITER_CLASS: type | None = None


def _writer_class() -> type:
    global _WRITER_CLASS  # noqa: PLW0603 - resolved once per process
    if _WRITER_CLASS is None:
        _WRITER_CLASS = _fast_writer_class()
    return _WRITER_CLASS


def _close_at_exit(ref: weakref.ref) -> None:
    writer = ref()
    if writer is not None:
        try:
            writer.close()
        except Exception as exc:  # noqa: BLE001 - nothing left to report to at exit
            warnings.warn(f'closing bag at exit failed: {exc}', RuntimeWarning, stacklevel=1)


class BagWriter:
    """
    Write a rosbag2-compatible MCAP bag directory.

    Parameters
    ----------
    bag_dir : str or Path
        Bag directory to create; it must not exist or be empty. The MCAP file is
        ``<bag_dir>/<basename>_0.mcap`` as ``ros2 bag record`` names it.
    compression : {'zstd', 'lz4', 'none'}
        MCAP chunk compression.
    compression_level : int, optional
        zstd level of the chunks, 1..22 (only with ``compression='zstd'``); default: the
        ``mcap`` library's, 3. Readers need not know it (a zstd frame decodes the same way
        whatever the level). Lower is faster and larger: on the offline chain's streams level
        1 compresses a chunk in half the time of level 3, to a file about 2 % larger. Only
        the writer the fast path uses honours it; with another ``mcap`` version
        (:func:`fast_path_verified`) the library's level is used and
        :attr:`compression_level` says so (``None``).
    chunk_interval_s : float
        Longest span of log time [s] one chunk covers before it is flushed to the file (> 0).
    chunk_size_bytes : int
        Uncompressed size [bytes] at which a chunk is flushed regardless of time (>= 1024).
    custom_data : mapping of str to str, optional
        Stored in ``metadata.yaml`` ``custom_data`` and in the ``rosbag2`` record; keys of
        :meth:`set_custom_data` calls are added until close. ``crane_ehs.version`` is always set.
    metadata : mapping of str to mapping of str to str, optional
        Extra MCAP metadata records (name -> key/value), written at the start of the file.
    time_order : {'clamp', 'reject'}
        What to do with a message whose log time is earlier than the previous one.
    overwrite : bool
        Remove an existing non-empty ``bag_dir`` first instead of refusing.

    Examples
    --------
    >>> with BagWriter(tmp / 'run') as w:                       # doctest: +SKIP
    ...     w.add_topic('/crane/ehs/power', 'std_msgs/msg/Float64')
    ...     w.write('/crane/ehs/power', cdr_bytes, log_time_ns=1_000_000_000)
    """

    def __init__(
        self,
        bag_dir: str | Path,
        *,
        compression: str = 'zstd',
        compression_level: int | None = None,
        chunk_interval_s: float = 1.0,
        chunk_size_bytes: int = 1024 * 1024,
        custom_data: Mapping[str, str] | None = None,
        metadata: Mapping[str, Mapping[str, str]] | None = None,
        time_order: str = 'clamp',
        overwrite: bool = False,
    ) -> None:
        import mcap.writer as mw

        if compression not in _COMPRESSIONS:
            msg = f'compression {compression!r} is not one of {_COMPRESSIONS}'
            raise ValueError(msg)
        if compression_level is not None and (
                compression != 'zstd' or isinstance(compression_level, bool)
                or not isinstance(compression_level, int) or not 1 <= compression_level <= 22):
            msg = (f'compression_level = {compression_level!r} is out of range; allowed: an '
                   "integer 1..22 with compression='zstd'")
            raise ValueError(msg)
        if time_order not in _TIME_ORDERS:
            msg = f'time_order {time_order!r} is not one of {_TIME_ORDERS}'
            raise ValueError(msg)
        try:
            interval = float(chunk_interval_s)
        except (TypeError, ValueError):
            interval = float('nan')
        if not interval > 0.0 or interval == float('inf'):
            msg = f'chunk_interval_s = {chunk_interval_s!r} s is outside (0, inf)'
            raise ValueError(msg)
        if not isinstance(chunk_size_bytes, int) or chunk_size_bytes < 1024:
            msg = f'chunk_size_bytes = {chunk_size_bytes!r} is outside [1024, inf)'
            raise ValueError(msg)
        self._custom = {'crane_ehs.version': _package_version()}
        self._custom.update(_check_str_map('custom_data', custom_data))
        extra_records = {}
        for name, record in (metadata or {}).items():
            if not isinstance(name, str) or name == 'rosbag2':
                msg = f'metadata record name {name!r} must be a str other than "rosbag2"'
                raise ValueError(msg)
            extra_records[name] = _check_str_map(f'metadata[{name!r}]', record)

        self.path = Path(bag_dir)
        if self.path.exists() and (not self.path.is_dir() or any(self.path.iterdir())):
            if not overwrite:
                msg = f'{self.path}: exists and is not an empty directory (pass overwrite=True)'
                raise BagError(msg)
            if self.path.is_dir():
                shutil.rmtree(self.path)
            else:
                self.path.unlink()
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            self.file_name = f'{self.path.name}_0.mcap'
            self.file_path = self.path / self.file_name
            self._stream = open(self.file_path, 'wb')  # noqa: SIM115 - closed in close()
        except OSError as exc:
            msg = f'{self.path}: cannot create bag: {exc.strerror or exc}'
            raise BagError(msg) from None

        comp = {'zstd': mw.CompressionType.ZSTD, 'lz4': mw.CompressionType.LZ4,
                'none': mw.CompressionType.NONE}[compression]
        # Chunking is driven here (time and size), so the library's own size trigger is off.
        self._mcap = _writer_class()(self._stream, chunk_size=2**62, compression=comp,
                                     enable_crcs=True)
        if compression_level is not None and not hasattr(self._mcap, 'zstd_level'):
            compression_level = None  # the plain library writer: its own level
        if compression_level is not None:
            self._mcap.zstd_level = compression_level
        self._mcap.start(profile='ros2',
                         library=f'crane_ehs {_package_version()}; mcap-python {_mcap_version()}')
        for name, record in extra_records.items():
            self._mcap.add_metadata(name, record)

        self.compression = compression
        #: zstd level in use; ``None``: the ``mcap`` library's (3), or no zstd.
        self.compression_level = compression_level
        self.chunk_interval_ns = round(interval * 1e9)
        self.chunk_size_bytes = chunk_size_bytes
        self.time_order = time_order
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._topics: list[dict[str, Any]] = []
        self._counts: dict[str, int] = {}
        self._by_channel: dict[int, str] = {}
        self._channel_counts: dict[int, int] = {}
        self._start_ns: int | None = None
        self._last_ns = 0  # also the lower bound of valid log times
        self._chunk_start_ns = -1
        self._chunk_bytes = 0
        self._chunk_messages = 0
        self._flushed = ({}, None, None)  # counts, start, end of the data safely in the file
        self.clamped_count = 0
        self.rejected_count = 0
        self.chunks_flushed = 0
        self._closed = False
        self._in_write = False
        self._write_metadata_file(final=False)
        atexit.register(_close_at_exit, weakref.ref(self))

    # -- topics ---------------------------------------------------------------------------
    def add_topic(
        self,
        topic: str,
        msg_type: str,
        *,
        offered_qos_profiles: Iterable[Any] | Any | None = None,
        type_hash: str | None = None,
    ) -> None:
        """
        Declare a topic (an MCAP channel) before writing messages on it.

        Parameters
        ----------
        topic : str
            Fully qualified topic name, e.g. ``'/crane/joint_states'``.
        msg_type : str
            ``pkg/msg/Type``, e.g. ``'sensor_msgs/msg/JointState'``.
        offered_qos_profiles : list of (rclpy QoSProfile or dict), optional
            The publishers' QoS; default one reliable, volatile, keep-last-10 profile.
        type_hash : str, optional
            ``RIHS01_...`` as the publishers announce it; default the installed type's hash.

        Raises
        ------
        ValueError
            Bad topic or type name, or the topic already exists with another type.
        """
        self._check_open()
        if self._register_topic(topic, msg_type, offered_qos_profiles, type_hash):
            self._write_metadata_file(final=False)

    def add_topics(self, topics: Iterable[tuple[str, str] | tuple[str, str, Any]]) -> None:
        """
        Declare several topics at once: ``(topic, msg_type[, offered_qos_profiles])`` each.

        The same as :meth:`add_topic` for each in turn (with the installed type's hash), with
        ``metadata.yaml`` rewritten once at the end instead of after every topic. An invalid
        entry raises before any later one is declared; the earlier ones stay declared and are
        written to ``metadata.yaml``.
        """
        self._check_open()
        added = False
        try:
            for entry in topics:
                if isinstance(entry, (str, bytes)) or len(entry) not in (2, 3):
                    msg = f'topic entry {entry!r}: expected (topic, type[, qos profiles])'
                    raise ValueError(msg)
                topic, msg_type, *qos = entry
                added |= self._register_topic(topic, msg_type, qos[0] if qos else None, None)
        finally:
            if added:
                self._write_metadata_file(final=False)

    def _register_topic(self, topic: str, msg_type: str, offered_qos_profiles: Any,
                        type_hash: str | None) -> bool:
        """Declare one topic (no metadata.yaml write); False if it already existed."""
        if not isinstance(topic, str) or not topic.startswith('/') or ' ' in topic:
            msg = f'topic {topic!r} must be a fully qualified name starting with "/"'
            raise ValueError(msg)
        pkg, sub, name = split_type(msg_type)
        msg_type = f'{pkg}/{sub}/{name}'
        if topic in self._channels:
            known = next(t['type'] for t in self._topics if t['name'] == topic)
            if known != msg_type:
                msg = f'topic {topic!r} already recorded with type {known}, not {msg_type}'
                raise ValueError(msg)
            return False
        if offered_qos_profiles is None:
            profiles = [_qos.default_profile()]
        else:
            profiles = _qos.normalize_profiles(offered_qos_profiles)
        schema_id = self._schemas.get(msg_type)
        if schema_id is None:
            try:
                d = message_definition(msg_type)
                encoding, text, installed_hash = d.encoding, d.text, d.type_hash
            except BagError as exc:
                # rosbag2 records such topics with an empty 'unknown' definition.
                warnings.warn(f'{self.file_path}: {exc}; schema left empty', RuntimeWarning,
                              stacklevel=3)
                encoding, text, installed_hash = 'unknown', '', ''
            schema_id = self._mcap.register_schema(msg_type, encoding, text.encode('utf-8'))
            self._schemas[msg_type] = schema_id
        else:
            installed_hash = next(
                (t['type_description_hash'] for t in self._topics if t['type'] == msg_type), '')
        digest = type_hash if type_hash else installed_hash
        channel_id = self._mcap.register_channel(
            topic, 'cdr', schema_id,
            {'offered_qos_profiles': _qos.profiles_to_yaml(profiles), 'topic_type_hash': digest},
        )
        self._channels[topic] = channel_id
        self._by_channel[channel_id] = topic
        self._channel_counts[channel_id] = 0
        self._topics.append({'name': topic, 'type': msg_type, 'offered_qos_profiles': profiles,
                             'type_description_hash': digest})
        return True

    @property
    def topics(self) -> dict[str, str]:
        """Topic name -> message type of every declared topic."""
        return {t['name']: t['type'] for t in self._topics}

    def set_custom_data(self, key: str, value: str) -> None:
        """Add or replace one ``custom_data`` entry (stored at the next flush and at close)."""
        self._custom.update(_check_str_map('custom_data', {key: value}))

    def set_status(self, status: str, reason: str) -> None:
        """
        Mark the bag as the record of a run that did not end normally.

        Parameters
        ----------
        status : {'interrupted', 'failed'}
            ``interrupted``: stopped on request (a signal), the data up to then is sound;
            ``failed``: the run broke off with an error.
        reason : str
            One line: what happened, and at which sim time.

        Stored in ``custom_data`` as ``crane_ehs.status`` / ``crane_ehs.status_reason`` (and
        written to ``metadata.yaml`` at once, so a crash before close keeps it).
        """
        if status not in _STATUSES:
            msg = f'status = {status!r}; allowed: {list(_STATUSES)}'
            raise ValueError(msg)
        one_line = ' '.join(str(reason).split())
        self._custom.update({STATUS_KEY: status, STATUS_REASON_KEY: one_line})
        if not self._closed:
            self._write_metadata_file(final=False)

    # -- messages -------------------------------------------------------------------------
    def write(
        self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int | None = None
    ) -> None:
        """
        Write one serialized (CDR) message.

        Parameters
        ----------
        topic : str
            A topic declared with :meth:`add_topic`.
        data : bytes
            The message as rclpy serializes it.
        log_time_ns : int
            Receive time on the graph's clock [ns] (>= 0, non-decreasing; see ``time_order``).
        publish_time_ns : int, optional
            Sender's stamp [ns]; defaults to ``log_time_ns``.
        """
        try:
            channel_id = self._channels[topic]
        except KeyError:
            self._check_open()
            msg = f'{self.file_path}: topic {topic!r} was not added (call add_topic first)'
            raise BagError(msg) from None
        if type(log_time_ns) is not int:
            log_time_ns = self._as_ns('log_time_ns', log_time_ns)
        if log_time_ns < self._last_ns:
            if log_time_ns < 0:
                msg = f'log_time_ns = {log_time_ns} is outside [0, 2**63)'
                raise ValueError(msg)
            if self.time_order == 'reject':
                self.rejected_count += 1
                return
            self.clamped_count += 1
            log_time_ns = self._last_ns
        if publish_time_ns is None:
            publish_time_ns = log_time_ns
        elif type(publish_time_ns) is not int:
            publish_time_ns = self._as_ns('publish_time_ns', publish_time_ns)
        if self._closed:
            self._check_open()
        if self._chunk_messages == 0:
            self._chunk_start_ns = log_time_ns
            if self._start_ns is None:
                self._start_ns = log_time_ns
        elif log_time_ns - self._chunk_start_ns >= self.chunk_interval_ns:
            # The open chunk spans a full interval: it goes to the file before this message.
            self.flush()
            self._chunk_start_ns = log_time_ns
        self._in_write = True
        self._mcap.add_message(channel_id, log_time_ns, data, publish_time_ns)
        self._in_write = False
        self._last_ns = log_time_ns
        self._channel_counts[channel_id] += 1
        self._chunk_messages += 1
        self._chunk_bytes += len(data) + _MESSAGE_OVERHEAD
        if self._chunk_bytes >= self.chunk_size_bytes:
            self.flush()

    def write_rows(self, log_time_ns: Any, streams: Sequence[tuple[str, Any]],
                   extra: Sequence[tuple[int, str, bytes, int]] = ()) -> None:
        """
        Write one message per stream for each log time: row ``i`` is ``streams[0][1][i]``,
        ``streams[1][1][i]``, ... all at ``log_time_ns[i]``, in that order; ``extra``
        messages go in between.

        The file is byte for byte what :meth:`write` called for each message in that order
        writes (chunks close at the same messages); the records of a block are built with
        numpy instead of one call a message.

        Parameters
        ----------
        log_time_ns : array_like of int, shape (m,)
            Log times [ns]; non-decreasing and not before the last message written.
        streams : sequence of (topic, ndarray)
            A declared topic and its messages as a uint8 array of shape (m, size): every
            message on the topic in this block has the same length (fixed-layout CDR such as
            :mod:`crane_ehs.cdr` encodes).
        extra : sequence of (row, topic, data, log_time_ns)
            Single messages written before row ``row`` (``m``: after the last), rows
            non-decreasing; their log times must keep the order non-decreasing too.
        """
        import numpy as np

        t = np.asarray(log_time_ns)
        m = int(t.shape[0]) if t.ndim == 1 else -1
        data = [np.asarray(d) for _, d in streams]
        if m < 0 or not streams or any(
                d.dtype != np.uint8 or d.ndim != 2 or d.shape[0] != m for d in data):
            msg = ('write_rows: log_time_ns must be 1-D and every stream a uint8 array of '
                   f'shape (m, size) with m = len(log_time_ns); got {t.shape} and '
                   f'{[d.shape for d in data]}')
            raise ValueError(msg)
        rows_at = [int(x[0]) for x in extra]
        if any(not 0 <= r <= m for r in rows_at) or rows_at != sorted(rows_at):
            msg = f'write_rows: extra rows {rows_at} must be non-decreasing within [0, {m}]'
            raise ValueError(msg)
        if m == 0 and not extra:
            return
        self._check_open()
        ids = []
        for topic in [tp for tp, _ in streams] + [x[1] for x in extra]:
            if topic not in self._channels:
                msg = f'{self.file_path}: topic {topic!r} was not added (call add_topic first)'
                raise BagError(msg)
            ids.append(self._channels[topic])
        n_s = len(streams)
        n_x = len(extra)
        t_x = np.array([x[3] for x in extra], dtype=np.int64)
        sizes = np.array([d.shape[1] for d in data], dtype=np.int64)
        # Per message in write order: channel, log time, record size.
        at_x = np.array(rows_at, dtype=np.int64) * n_s
        chan = np.insert(np.tile(np.asarray(ids[:n_s], dtype=np.int64), m), at_x, ids[n_s:])
        times_j = np.insert(np.repeat(t, n_s), at_x, t_x) if m else t_x
        fast = hasattr(self._mcap, 'add_records') and np.issubdtype(t.dtype, np.integer) and \
            times_j.size > 0 and int(times_j[0]) >= self._last_ns and \
            bool(np.all(times_j[1:] >= times_j[:-1]))
        if not fast:
            # Out-of-order times (clamped or rejected), non-integer times or the plain mcap
            # writer: one message at a time, with write()'s checks.
            given = np.asarray(log_time_ns)
            k = 0
            for i in range(m + 1):
                while k < n_x and rows_at[k] == i:
                    _, topic, blob, tn = extra[k]
                    self.write(topic, blob, tn)
                    k += 1
                if i < m:
                    for (topic, _), d in zip(streams, data):
                        self.write(topic, d[i].tobytes(), given[i].item())
            return
        head = 1 + 8 + 2 + 4 + 8 + 8  # opcode, length, channel, sequence, log and publish time
        row = np.zeros((m, int(np.sum(sizes)) + head * n_s), dtype=np.uint8)
        times = t.astype('<u8').view(np.uint8).reshape(m, 8)
        at = 0
        for cid, d, size in zip(ids, data, sizes):
            row[:, at] = 0x05  # Message opcode
            row[:, at + 1:at + 9] = np.frombuffer(
                np.array([head - 9 + size], dtype='<u8').tobytes(), dtype=np.uint8)
            row[:, at + 9:at + 11] = np.frombuffer(
                np.array([cid], dtype='<u2').tobytes(), dtype=np.uint8)
            row[:, at + 15:at + 23] = times  # log time (sequence 0 before it)
            row[:, at + 23:at + 31] = times  # publish time = log time
            row[:, at + head:at + head + size] = d
            at += head + int(size)
        size_x = np.array([len(x[2]) for x in extra], dtype=np.int64)
        rec = np.insert(np.tile(sizes + head, m), at_x, size_x + head)
        starts = np.concatenate(([0], np.cumsum(rec)))
        counted = np.concatenate(([0], np.cumsum(rec - head + _MESSAGE_OVERHEAD)))
        if n_x:
            pieces, prev = [], 0
            flat_rows = memoryview(row.reshape(-1))
            width = row.shape[1]
            for (r, _topic, blob, tn), cid in zip(extra, ids[n_s:]):
                pieces.append(flat_rows[prev * width:r * width])
                pieces.append(_RECORD_HEAD(0x05, head - 9 + len(blob), cid, 0, tn, tn))
                pieces.append(blob)
                prev = r
            pieces.append(flat_rows[prev * width:])
            flat = memoryview(b''.join(pieces))
        else:
            flat = memoryview(row.reshape(-1))
        total = chan.size
        j = 0
        while j < total:
            if self._chunk_messages == 0:
                self._chunk_start_ns = int(times_j[j])
                if self._start_ns is None:
                    self._start_ns = self._chunk_start_ns
            # write() flushes before the first message a full interval past the chunk start,
            # and after the message that fills chunk_size_bytes.
            k_time = max(j, int(np.searchsorted(
                times_j, self._chunk_start_ns + self.chunk_interval_ns, side='left')))
            room = self.chunk_size_bytes - self._chunk_bytes
            k_size = int(np.searchsorted(counted, counted[j] + room, side='left')) - 1
            end, flush = total, False
            if k_time < total and k_time <= k_size:
                end, flush = k_time, True
            elif k_size < total:
                end, flush = k_size + 1, True
            if end > j:
                part = chan[j:end]
                first = list(dict.fromkeys(part[:n_s + n_x + 1].tolist()))
                if len(first) < len(set(ids)):
                    first = list(dict.fromkeys(part.tolist()))
                self._in_write = True
                self._mcap.add_records(flat[starts[j]:starts[end]], starts[j:end] - starts[j],
                                       part, times_j[j:end], first)
                self._in_write = False
                for c in first:
                    self._channel_counts[c] += int(np.count_nonzero(part == c))
                self._chunk_messages += end - j
                self._chunk_bytes += int(counted[end] - counted[j])
                self._last_ns = int(times_j[end - 1])
            if flush:
                self.flush()
            j = end

    def write_message(
        self, topic: str, msg: Any, log_time_ns: int, publish_time_ns: int | None = None
    ) -> None:
        """Serialize an rclpy message with ``rclpy.serialization`` and :meth:`write` it."""
        from rclpy.serialization import serialize_message

        self.write(topic, serialize_message(msg), log_time_ns, publish_time_ns)

    @staticmethod
    def _as_ns(name: str, value: Any) -> int:
        try:
            ns = int(value)
        except (TypeError, ValueError, OverflowError):
            ns = -1
        if ns < 0 or ns != value:
            msg = f'{name} = {value!r} is not an integer in [0, 2**63) nanoseconds'
            raise ValueError(msg)
        return ns

    @property
    def message_count(self) -> int:
        """Messages written so far (including the open chunk)."""
        return sum(self._channel_counts.values())

    @property
    def flushed_count(self) -> int:
        """Messages in closed chunks: what survives if the process is killed now."""
        return sum(self._flushed[0].values())

    def count(self, topic: str) -> int:
        """Messages written so far on ``topic`` (0 if it was not added)."""
        cid = self._channels.get(topic)
        return 0 if cid is None else self._channel_counts[cid]

    @property
    def counts(self) -> dict[str, int]:
        """Messages written so far per topic."""
        return {self._by_channel[c]: n for c, n in self._channel_counts.items()}

    # -- flushing and closing -------------------------------------------------------------
    def flush(self) -> None:
        """
        Close the open chunk, hand it to the operating system and update ``metadata.yaml``.

        After this returns, everything written so far survives the process being killed. Does
        nothing when the open chunk is empty.
        """
        if self._closed or self._chunk_messages == 0:
            return
        try:
            self._mcap.flush()
        except OSError as exc:
            msg = f'{self.file_path}: write failed: {exc.strerror or exc}'
            raise BagError(msg) from None
        self.chunks_flushed += 1
        self._chunk_messages = 0
        self._chunk_bytes = 0
        self._flushed = (self.counts, self._start_ns, self._last_ns)
        self._write_metadata_file(final=False)

    def _info(self, final: bool) -> dict[str, Any]:
        counts, start, end = (self.counts, self._start_ns, self._last_ns) if final \
            else self._flushed
        if start is None:
            end = None
        return bag_info(file_name=self.file_name, topics=self._topics, counts=counts,
                        start_ns=start, end_ns=end, custom_data=self._custom)

    def _write_metadata_file(self, final: bool) -> None:
        try:
            write_metadata(self.path, self._info(final))
        except OSError as exc:
            msg = f'{self.path}: cannot write metadata.yaml: {exc.strerror or exc}'
            raise BagError(msg) from None

    def close(self) -> None:
        """
        Finish the bag: last chunk, ``rosbag2`` metadata record, summary, footer, final
        ``metadata.yaml``. Safe to call more than once.
        """
        if self._closed:
            return
        if self._in_write:
            # An exception (e.g. KeyboardInterrupt) arrived inside the MCAP library: the open
            # chunk may hold a torn record. Leave the file as a crash would (closed chunks
            # intact, no summary) rather than finish it with damaged data.
            self._closed = True
            self._stream.close()
            warnings.warn(f'{self.file_path}: a write was interrupted; the bag was left '
                          'unfinished (the open chunk is lost, the rest reads back)',
                          RuntimeWarning, stacklevel=2)
            return
        self.flush()
        self._closed = True
        try:
            info = self._info(final=True)
            self._mcap.add_metadata(
                'rosbag2', {'serialized_metadata': serialize(info), 'ROS_DISTRO': ROS_DISTRO})
            self._mcap.finish()
            self._stream.close()
        except OSError as exc:
            msg = f'{self.file_path}: finishing the file failed: {exc.strerror or exc}'
            raise BagError(msg) from None
        self._write_metadata_file(final=True)
        if self.clamped_count:
            warnings.warn(
                f'{self.file_path}: {self.clamped_count} message(s) had a log time earlier '
                "than their predecessor and were written at the predecessor's time",
                RuntimeWarning, stacklevel=2)

    @property
    def write_interrupted(self) -> bool:
        """Whether an exception left a write unfinished (the open chunk may be torn)."""
        return self._in_write

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` has run."""
        return self._closed

    def _check_open(self) -> None:
        if self._closed:
            msg = f'{self.file_path}: bag is closed'
            raise BagError(msg)

    def __enter__(self) -> BagWriter:  # noqa: PYI034 - Self needs Python 3.11
        return self

    def __exit__(self, exc_type: type | None, exc: BaseException | None,
                 tb: object) -> None:
        if exc is not None and not self._closed and STATUS_KEY not in self._custom:
            text = str(exc).strip()
            reason = f'{exc_type.__name__}: {text}' if text else exc_type.__name__
            self.set_status('interrupted' if isinstance(exc, KeyboardInterrupt) else 'failed',
                            reason)
        self.close()
