"""Shadows: ray casting (ground truth, per-vertex masks), silhouettes and shadow
volumes, and the course's counting algorithm per pixel."""
