# expect: controller.film_segment = 1: thick-film sensors exist on the vertebra chain only (plant.kind = chain)
# expect: sensors.film.rate_filter = -0.1: must be >= 0
controller: {kind: theorem2, film_segment: 1}
sensors: {film: {rate_filter: -0.1}}
