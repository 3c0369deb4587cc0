"""The physics: the vehicle and the train, the wheel-rail contact, the track (rail, supports,
receptance) and the irregularities. No solver, no outputs: these modules build matrices and
laws that the model and the solver use."""
