"""Designs and exports of the built-in examples, made once per test session and shared."""

from __future__ import annotations

import pytest

import chacra
from chacra.examples import example, example_names
from chacra.fabrication import FabricationSettings, plan_fabrication
from chacra.fabrication.outputs import export_files


@pytest.fixture(scope="session")
def designed():
    """Every built-in example designed with the defaults: name -> layered Mechanism."""
    return {name: chacra.design(example(name), allow_unbuildable=True) for name in example_names()}


@pytest.fixture(scope="session")
def plans(designed):
    """name -> FabricationPlan with the default settings."""
    return {name: plan_fabrication(mechanism) for name, mechanism in designed.items()}


@pytest.fixture(scope="session")
def exports(designed, plans):
    """name -> Export (every output file as bytes) with the default settings."""
    return {name: export_files(designed[name], plan=plans[name]) for name in designed}


@pytest.fixture(scope="session")
def settings():
    return FabricationSettings()
