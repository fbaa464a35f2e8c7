"""Simulation backends behind one small vectorised interface (`interface.VecEnv`)."""
