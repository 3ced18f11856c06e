from aurora_core.schedule import encoder_update_iterations


def test_encoder_updates_at_10_30_60_100_150():
    assert encoder_update_iterations(150) == [10, 30, 60, 100, 150]
    assert encoder_update_iterations(9) == []
    assert encoder_update_iterations(15_000)[-1] <= 15_000
