"""
Serve a crane over OPC UA, shaped like OPC 40020-1 (Cranes and Hoists).

The hoisting axis of a CraneMotionDeviceSystem (ActualPosition = hook height [m],
ActualSpeed [m/s], ActualAcceleration [m/s^2], ActualLoad/Mass [kg], brake state, with
EngineeringUnits and EURange) and the bottom-block sheave as a second axis (angle [rad],
rate [rad/s]) are fed by the hoist model running a scenario, in real time or --rate times
faster, or by a recording (--from: a bag with /crane/joint_states or a `crane-ehs hoist`
CSV; the sheave axis only if the recording has the sheave). See docs/opcua.md.

Examples:
  crane-ehs opcua-server                               # opc.tcp://127.0.0.1:4840
  crane-ehs opcua-server --rate 10 --duration 120
  crane-ehs opcua-server --from out/bag --port 4841
  crane-ehs opcua-server --cert server.der --key server.pem --users users.txt \
      --security Basic256Sha256_SignAndEncrypt
"""

from __future__ import annotations

import argparse
import asyncio
import logging
import sys

__all__ = ['add_arguments', 'run']


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``crane-ehs opcua-server``."""
    parser.add_argument('--host', default='127.0.0.1',
                        help='address to bind (default 127.0.0.1; 0.0.0.0 exposes the '
                        'server on every interface)')
    parser.add_argument('--port', type=int, default=4840, help='TCP port (default 4840)')
    parser.add_argument('--nodesets', metavar='DIR',
                        help='directory with the official NodeSet2 files (DI, Machinery, '
                        'Robotics, CranesHoists) to import; default: a documented subset')
    parser.add_argument('--from', dest='source', metavar='SOURCE',
                        help='serve a recording (bag or CSV) instead of the hoist model')
    parser.add_argument('--config', metavar='FILE',
                        help='ROS 2 parameter file for the hoist model (default: installed '
                        'config/crane.yaml)')
    parser.add_argument('--scenario', metavar='FILE', help='scenario YAML for the hoist model')
    parser.add_argument('--duration', type=float, metavar='S',
                        help='sim seconds to serve (default: the whole scenario)')
    parser.add_argument('--sample-rate', type=float, default=100.0, metavar='HZ',
                        help='samples per sim second (default 100)')
    parser.add_argument('--rate', type=float, default=1.0,
                        help='sim seconds per wall second (default 1: real time)')
    parser.add_argument('--lead-in', type=float, default=0.0, metavar='S',
                        help='sim seconds of the crane at rest before the scenario')
    parser.add_argument('--load-mass', type=float, default=0.0, metavar='KG',
                        help='ActualLoad/Mass served with --from [kg]')
    parser.add_argument('--security', nargs='+', default=None,
                        choices=('None', 'Basic256Sha256_Sign', 'Basic256Sha256_SignAndEncrypt'),
                        help='endpoint security policies (default: None; with --cert: both '
                        'Basic256Sha256 modes)')
    parser.add_argument('--cert', metavar='FILE', help='server certificate (DER or PEM)')
    parser.add_argument('--key', metavar='FILE', help='server private key (PEM)')
    parser.add_argument('--users', metavar='FILE',
                        help='name:password lines; sessions must log in (no anonymous access)')
    parser.add_argument('--keep-serving', action='store_true',
                        help='after the data ends, keep the server up until Ctrl-C')


def run(args: argparse.Namespace) -> int:
    """Execute ``crane-ehs opcua-server``."""
    from crane_ehs.opcua.server import (
        CraneServer,
        hoist_samples,
        read_user_file,
        recording_samples,
        serve,
    )

    logging.basicConfig(level=logging.WARNING, format='%(levelname)s %(name)s: %(message)s')
    if args.rate <= 0 or args.sample_rate <= 0:
        msg = '--rate and --sample-rate must be > 0'
        raise ValueError(msg)
    if args.host == '0.0.0.0':  # noqa: S104 - warning about exactly this
        print('crane-ehs opcua-server: warning: --host 0.0.0.0 serves on every network '
              'interface; use security and a user file on any shared network', file=sys.stderr)
    if bool(args.cert) != bool(args.key):
        msg = '--cert and --key go together'
        raise ValueError(msg)
    security = args.security or (('Basic256Sha256_Sign', 'Basic256Sha256_SignAndEncrypt')
                                 if args.cert else ('None',))
    users = read_user_file(args.users) if args.users else None
    sheave = True
    if args.source:
        samples = recording_samples(args.source, load_mass_kg=args.load_mass)
        sheave = samples.has_sheave
        if not sheave:
            print(f'crane-ehs opcua-server: note: no bottom-block sheave axis served '
                  f'({samples.sheave_absent})', file=sys.stderr)
    else:
        from crane_ehs.simulation import ChainConfig

        cfg = ChainConfig.load(args.config, scenario=args.scenario, duration_s=args.duration)
        samples = hoist_samples(cfg, sample_hz=args.sample_rate, lead_in_s=args.lead_in)
    server = CraneServer(host=args.host, port=args.port, nodesets_dir=args.nodesets,
                         security=tuple(security), certificate_file=args.cert,
                         private_key_file=args.key, users=users, sheave_axis=sheave)

    async def main() -> int:
        try:
            await server.start()
        except OSError as exc:
            msg = f'cannot listen on {server.endpoint}: {exc.strerror or exc}'
            raise ValueError(msg) from None
        print(f'serving {server.endpoint} ({", ".join(security)}'
              f'{", users required" if users else ""}) at {args.rate:g}x real time',
              flush=True)
        try:
            n = await serve(server, samples, rate=args.rate)
            print(f'served {n} samples', flush=True)
            if args.keep_serving:
                await asyncio.Event().wait()
        finally:
            await server.stop()
        return 0

    try:
        return asyncio.run(main())
    except KeyboardInterrupt:
        return 0
