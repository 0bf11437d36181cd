model M
  Real x(stateSelect = StateSelect.never, start = 0, fixed = true);
equation
  der(x) = 1;
end M;
