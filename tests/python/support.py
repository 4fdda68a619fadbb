"""Skipping where Gymnasium or SB3 are missing (../shared/pydeps absent)."""
import pytest

NO_PYDEPS = ("Gymnasium/Stable-Baselines3 not found (../shared/pydeps is absent): "
             "pip install gymnasium==0.29.1 stable-baselines3==2.2.1 brings them")


def import_or_skip(name):
    try:
        return __import__(name, fromlist=["_"])
    except ImportError:
        pytest.skip(NO_PYDEPS)
