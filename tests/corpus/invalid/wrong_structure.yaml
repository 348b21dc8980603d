# The sections exist but have the wrong shape.
machine: pc05
cylinders: 5
