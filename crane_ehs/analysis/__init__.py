"""Design-space analysis built on :mod:`crane_ehs.core`: sweeps, Lyapunov maps, plots."""
