"""The sortie batch of benchmarks/energy_checks.py is the profile route_profile builds."""

import numpy as np

from truckdrone.benchmarks.energy_checks import sortie_batch
from truckdrone.energy import get_model, preset
from truckdrone.energy.profile import SegmentKind, route_profile


def test_sortie_batch_rows_equal_route_profiles():
    p = preset("zhang-small")
    batch = sortie_batch(p.drone, 50, 3000.0, seed=4)
    model = get_model("r2", p.drone, p.environment)
    energy = model.profile_energy_j(batch)
    for row in range(0, 50, 7):
        cruise = batch.kind[row] == SegmentKind.CRUISE
        legs = batch.duration_s[row][cruise] * batch.ground_speed_m_s[row][cruise]
        loads = batch.payload_kg[row][cruise]
        hover = batch.duration_s[row][batch.kind[row] == SegmentKind.HOVER][0]
        single = route_profile(list(legs), [loads[0] - loads[1], loads[1]], p.drone, service_times_s=60.0,
                               final_hover_s=float(hover))
        assert np.array_equal(single.kind, batch.kind[row])
        np.testing.assert_allclose(single.duration_s, batch.duration_s[row], rtol=1e-12)
        np.testing.assert_allclose(single.payload_kg, batch.payload_kg[row], rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(model.profile_energy_j(single), energy[row], rtol=1e-12)
