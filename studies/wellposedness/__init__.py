"""Study: wellposedness (see studies/__init__.py)."""
