"""Headless rendering (MuJoCo offscreen) and browser-playable video writing."""
