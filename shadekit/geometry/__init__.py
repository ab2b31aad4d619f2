"""Mesh preparation, normals and the camera transform (pure array functions)."""
