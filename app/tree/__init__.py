"""Behaviour trees from YAML: node declarations, the loader, rendering and hot reload."""
