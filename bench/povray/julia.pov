// The same view as qjulia's scenes/default.toml: c = (-0.2, 0.8, 0, 0), 12 iterations,
// slice through 1, i, j; one directional light with shadows.
camera { location <0, 0.4, 3.2> look_at <0, 0, 0> angle 40 * 16/9 right x*16/9 }
light_source { <0.5, 1.0, 0.6> * 100 color rgb <1, 0.97, 0.9> parallel point_at <0, 0, 0> }
background { color rgb <0.05, 0.06, 0.08> }
julia_fractal {
  <-0.2, 0.8, 0, 0>
  quaternion sqr
  max_iteration 12
  precision 400
  slice <0, 0, 0, 1>, 0
  pigment { color rgb <0.9, 0.55, 0.3> }
  finish { specular 0.4 }
}
