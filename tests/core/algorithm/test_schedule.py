from aurora_core.algorithm.schedule import encoder_update_iterations


def test_encoder_updates_at_10_30_60_100_150():
    assert encoder_update_iterations(151) == [10, 30, 60, 100, 150]
    assert encoder_update_iterations(10) == []


def test_no_update_falls_on_the_last_iteration():
    assert encoder_update_iterations(150) == [10, 30, 60, 100]
    assert encoder_update_iterations(100) == [10, 30, 60]


def test_the_paper_schedule_is_unchanged():
    assert encoder_update_iterations(15_000)[-1] == 14_850
    assert len(encoder_update_iterations(15_000)) == 54
