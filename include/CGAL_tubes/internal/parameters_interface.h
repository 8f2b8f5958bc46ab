// Copyright (c) 2026 CGAL_tubes developers.
// SPDX-License-Identifier: GPL-3.0-or-later

// The named parameters of CGAL_tubes that CGAL does not have, as
// CGAL_TUBES_add_named_parameter(tag type, tag value, function name), the way CGAL lists its own in
// <CGAL/STL_Extension/internal/parameters_interface.h>. No include guard: parameters.h includes
// this list several times with different definitions of the macro. Each parameter is documented,
// with its default, at the functions that read it (and, for the method's knobs, next to the
// member of the parameter struct it overrides, where the default is stated).

#ifndef CGAL_TUBES_add_named_parameter // included on its own: the list expands to nothing
#define CGAL_TUBES_add_named_parameter(X, Y, Z)
#define CGAL_TUBES_PARAMETERS_INTERFACE_ALONE
#endif

// The centerline graph.
CGAL_TUBES_add_named_parameter(vertex_radius_map_t, vertex_radius_map, vertex_radius_map)
CGAL_TUBES_add_named_parameter(roots_t, roots, roots)

// The outputs.
CGAL_TUBES_add_named_parameter(triangle_patch_t, triangle_patch, triangle_patch_map)
CGAL_TUBES_add_named_parameter(vertex_origin_t, vertex_origin, vertex_origin_map)
CGAL_TUBES_add_named_parameter(triangle_to_polygon_t, triangle_to_polygon, triangle_to_polygon)

// Every knob at once (what the command line and the presets use).
CGAL_TUBES_add_named_parameter(meshing_parameters_t, meshing_parameters, meshing_parameters)
CGAL_TUBES_add_named_parameter(resolution_t, resolution, resolution)

// Every knob of one stage at once (the seed that the individual knobs override).
CGAL_TUBES_add_named_parameter(thinning_parameters_t, thinning_parameters, thinning_parameters)
CGAL_TUBES_add_named_parameter(initial_mesh_parameters_t, initial_mesh_parameters, initial_mesh_parameters)
CGAL_TUBES_add_named_parameter(refinement_parameters_t, refinement_parameters, refinement_parameters)

// Stage 0 (paper 3.1).
CGAL_TUBES_add_named_parameter(influence_factor_t, influence_factor, influence_factor)

// Stage 1 (paper 3.2).
CGAL_TUBES_add_named_parameter(ring_tolerance_t, ring_tolerance, ring_tolerance)
CGAL_TUBES_add_named_parameter(snap_to_creases_t, snap_to_creases, snap_to_creases)
CGAL_TUBES_add_named_parameter(repair_rounds_t, repair_rounds, repair_rounds)
// Output caps (Tube_meshing_parameters::max_simplex_vertices, max_triangles).
CGAL_TUBES_add_named_parameter(max_simplex_vertices_t, max_simplex_vertices, max_simplex_vertices)
CGAL_TUBES_add_named_parameter(max_triangles_t, max_triangles, max_triangles)

// Stage 2 (paper 3.3).
CGAL_TUBES_add_named_parameter(alpha_t, alpha, alpha)
CGAL_TUBES_add_named_parameter(beta_t, beta, beta)
CGAL_TUBES_add_named_parameter(gamma_t, gamma, gamma)
CGAL_TUBES_add_named_parameter(rigidity_t, rigidity, rigidity)
CGAL_TUBES_add_named_parameter(keep_min_angle_t, keep_min_angle, keep_min_angle)
CGAL_TUBES_add_named_parameter(fit_surface_t, fit_surface, fit_surface)
// The segmentation force: the volume (a `Volume_image`), then its whole parameter struct.
CGAL_TUBES_add_named_parameter(segmentation_t, segmentation, segmentation)
CGAL_TUBES_add_named_parameter(segmentation_parameters_t, segmentation_parameters, segmentation_parameters)
// Which triangles of the refined mesh will be output, so that its checks judge those.
CGAL_TUBES_add_named_parameter(output_triangle_deviation_t, output_triangle_deviation, output_triangle_deviation)
// Which intersecting polygon pairs of the simplex mesh its checks accept (the input's overlaps).
CGAL_TUBES_add_named_parameter(allowed_self_intersections_t, allowed_self_intersections, allowed_self_intersections)

// The output triangulation and the figures.
// The `TriangleDeviation` the diagonals follow (triangulate_tube_mesh(), validate_tube_mesh()).
CGAL_TUBES_add_named_parameter(triangle_deviation_t, triangle_deviation, triangle_deviation)
// The genus of each closed surface validate_tube_mesh() expects: per tree, its cycle rank.
CGAL_TUBES_add_named_parameter(expected_genera_t, expected_genera, expected_genera)
CGAL_TUBES_add_named_parameter(triangulate_near_surface_t, triangulate_near_surface, triangulate_near_surface)
CGAL_TUBES_add_named_parameter(unite_overlaps_t, unite_overlaps, unite_overlaps)
CGAL_TUBES_add_named_parameter(fine_retry_t, fine_retry, fine_retry)
CGAL_TUBES_add_named_parameter(compute_accuracy_t, compute_accuracy, compute_accuracy)
CGAL_TUBES_add_named_parameter(accuracy_samples_t, accuracy_samples, accuracy_samples)

#ifdef CGAL_TUBES_PARAMETERS_INTERFACE_ALONE
#undef CGAL_TUBES_add_named_parameter
#undef CGAL_TUBES_PARAMETERS_INTERFACE_ALONE
#endif
