# expect: integrater: unknown key (did you mean 'integrator'?)
# expect: sensors.angle_network.sampling.noise: unknown key (did you mean 'noise_std'?)
integrater: {dt: 1.0e-3}
sensors:
  angle_network:
    sampling: {noise: 0.1}
