"""Study: spatial (see studies/__init__.py)."""
