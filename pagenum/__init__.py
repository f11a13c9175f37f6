"""pagenum: exact enumeration of patch adjacency graphs (Buchegger & Jüttler)."""
