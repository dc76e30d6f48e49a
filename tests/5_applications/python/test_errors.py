"""The exception hierarchy: each kind of bad input raises its class, with the library's message."""

import pytest

import rmdp
from conftest import source_path


def test_every_class_derives_from_rmdp_error():
    for name in ("DomainSyntaxError", "DomainError", "TaskParameterError", "KnowledgeBaseError",
                 "ModelError", "AbstractionError", "PolicyFileError", "ConfinementError",
                 "SettingsError", "InvalidActionError"):
        assert issubclass(getattr(rmdp, name), rmdp.Error), name
    for name in ("TaskParameterError", "SettingsError", "InvalidActionError"):
        assert issubclass(getattr(rmdp, name), ValueError), name
    assert issubclass(rmdp.Interrupted, KeyboardInterrupt)
    assert not issubclass(rmdp.Interrupted, rmdp.Error)


def test_a_missing_file_is_file_not_found(tmp_path):
    missing = str(tmp_path / "nowhere.rmdp")
    with pytest.raises(FileNotFoundError) as caught:
        rmdp.Domain(missing)
    assert caught.value.filename == missing


def test_a_syntax_error_names_file_line_and_column():
    path = source_path("tests/5_applications/cli/data/syntax_error.rmdp")
    with pytest.raises(rmdp.DomainSyntaxError) as caught:
        rmdp.Domain(path)
    assert str(caught.value).startswith(path + ":3:")


def test_an_unknown_type_is_a_domain_error_at_its_place():
    path = source_path("tests/5_applications/cli/data/unknown_type.rmdp")
    with pytest.raises(rmdp.DomainError) as caught:
        rmdp.Domain(path)
    assert str(caught.value).startswith(path + ":")


def test_an_unknown_task_parameter(corridor_path):
    with pytest.raises(rmdp.TaskParameterError, match="nosuch"):
        rmdp.Domain(corridor_path).compile(nosuch="c1")
    with pytest.raises(rmdp.TaskParameterError, match="c9"):
        rmdp.Domain(corridor_path).compile(target="c9")


def test_a_parameter_of_the_wrong_type(corridor_path):
    with pytest.raises(TypeError, match="target"):
        rmdp.Domain(corridor_path).compile(target=["c1"])
    with pytest.raises(TypeError, match="bool"):
        rmdp.Domain(corridor_path).compile(target=True)


def test_a_bad_setting_names_the_keyword(corridor_path):
    with pytest.raises(rmdp.SettingsError) as caught:
        rmdp.Domain(corridor_path).compile(rmdp.CompileSettings(max_states=0))
    assert caught.value.setting == "max_states"
    assert str(caught.value).startswith("max_states must be at least 1")
    assert "CompileOptions" not in str(caught.value)


def test_a_state_limit_is_an_error_naming_it(corridor_path):
    with pytest.raises(rmdp.Error, match="2"):
        rmdp.Domain(corridor_path).compile(rmdp.CompileSettings(max_states=2))


def test_a_confined_child_past_its_memory_limit():
    path = source_path("tests/5_applications/cli/data/memory_hog.rmdp")
    settings = rmdp.CompileSettings(memory_limit_bytes=256 << 20, memory_budget=0)
    with pytest.raises(rmdp.Error):
        rmdp.Domain(path).compile(settings)
