"""Study: cavity (see studies/__init__.py)."""
