"""Web-map tiles under a latitude/longitude plan map: the right tiles, edge to edge over the area shown."""

from __future__ import annotations

import math

import pytest


import truckdrone as td
from truckdrone.energy.errors import InputError
from truckdrone.routing.html_report import report, tile_box, tile_images


def _edges(image) -> tuple[float, float, float, float]:
    """(south, north, west, east) of one tile image [deg]."""
    return image["y"] - image["sizey"], image["y"], image["x"], image["x"] + image["sizex"]


def test_the_tile_under_a_point_is_the_slippy_map_tile():
    # Lisbon (38.72 N, 9.14 W) lies in tile x = 15552, y = 12555 at zoom 15 (the deepest with 4 tiles here):
    # x = (lon + 180) / 360 * 2^15 = 15552.1, y = (1 - asinh(tan(lat)) / pi) / 2 * 2^15 = 12555.4
    images = tile_images((38.715, 38.725, -9.145, -9.135), "https://t/{z}/{x}/{y}.png", max_tiles=4)
    under = [im for im in images if _edges(im)[0] <= 38.72 < _edges(im)[1] and _edges(im)[2] <= -9.14 < _edges(im)[3]]
    assert [im["source"] for im in under] == ["https://t/15/15552/12555.png"]


def test_tiles_cover_the_area_edge_to_edge_at_the_deepest_zoom_allowed():
    box = tile_box([[38.69, -9.16], [38.75, -9.11], [38.72, -9.14]], aspect=1.8)
    south, north, west, east = box
    assert (east - west) * math.cos(math.radians(38.72)) == pytest.approx(1.8 * (north - south))
    images = tile_images(box, max_tiles=30)
    assert 1 < len(images) <= 30 and len(tile_images(box, max_tiles=len(images) - 1)) < len(images)
    edges = [_edges(im) for im in images]
    assert min(e[0] for e in edges) <= south and max(e[1] for e in edges) >= north
    assert min(e[2] for e in edges) <= west and max(e[3] for e in edges) >= east
    columns = sorted({(round(e[2], 9), round(e[3], 9)) for e in edges})
    rows = sorted({(round(e[0], 9), round(e[1], 9)) for e in edges})
    assert len(columns) * len(rows) == len(images)
    assert all(a[1] == b[0] for a, b in zip(columns, columns[1:]))
    assert all(a[1] == b[0] for a, b in zip(rows, rows[1:]))
    assert all(im["layer"] == "below" and im["sizing"] == "stretch" for im in images)


def _lisbon():
    m = td.Model(coordinates="latlon", name="lisbon")
    m.add_depot(38.72, -9.14)
    m.add_customer(38.73, -9.15, parcel_kg=0.5)
    m.add_customer(38.71, -9.12, parcel_kg=0.5)
    m.add_truck(speed_m_s=10)
    m.add_drone_type("matternet-m2", count=1)
    return m.data()


def test_the_tiled_map_shows_the_tiled_area_with_its_attribution():
    problem = _lisbon()
    fig = report(problem, td.Solution(truck_route=(0, 1, 2, 3)), tiles=True).figures["map"]
    south, north, west, east = tile_box(problem.coordinates, 1.8)
    assert list(fig.layout.xaxis.range) == [west, east] and list(fig.layout.yaxis.range) == [south, north]
    assert fig.layout.annotations[-1].text == "© OpenStreetMap contributors"
    assert all(im.source.startswith("https://tile.openstreetmap.org/") for im in fig.layout.images)
    assert len(fig.data) == len(report(problem, td.Solution(truck_route=(0, 1, 2, 3))).figures["map"].data)


def test_a_tile_template_needs_z_x_and_y():
    with pytest.raises(InputError, match="tile URL template"):
        report(_lisbon(), td.Solution(truck_route=(0, 1, 2, 3)), tiles="https://t/{z}/{x}.png")
