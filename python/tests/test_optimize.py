"""``hevis.optimize`` against ``hevis optimize``'s CSV (the same designs to the bit), its
history and determinism."""
import numpy as np

import hevis
from test_sweep import assert_same, cli_rows


def test_optimize_equals_the_cli_to_the_last_bit(hevis_cli):
    header, rows = cli_rows(
        hevis_cli, ["optimize", "suspension", "--population", "20", "--generations", "10",
                    "--seed", "3", "--ks", "lin:5000:30000:2", "--cs", "list:500,1000,1388"]
    )
    result = hevis.optimize("suspension", population=20, generations=10, seed=3,
                            ks="lin:5000:30000:2", cs=[500, 1000, 1388])
    assert_same(result, header, rows)
    assert set(result.columns[-3:]) == {"rank", "crowding", "violation"}
    assert len(result.history["hypervolume"]) == 11
    assert result.hypervolume == result.history["hypervolume"][-1]
    assert result.evaluations == 20 * 11


def test_optimize_with_constraints_and_all_equals_the_cli(hevis_cli):
    header, rows = cli_rows(
        hevis_cli, ["optimize", "suspension", "--population", "12", "--generations", "4",
                    "--constraint", "power_W>=1", "--all"]
    )
    result = hevis.optimize("suspension", population=12, generations=4,
                            constraints=["power_W>=1"], select="all")
    assert_same(result, header, rows)


def test_threads_do_not_change_a_bit():
    a = hevis.optimize("suspension", population=16, generations=5, threads=1)
    b = hevis.optimize("suspension", population=16, generations=5, threads=2)
    for name in a:
        if a[name].dtype.kind == "f":
            assert np.array_equal(a[name].view(np.int64), b[name].view(np.int64)), name
    assert a.hypervolume == b.hypervolume
