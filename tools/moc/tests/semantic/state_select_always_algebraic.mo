model M
  Real v(stateSelect = StateSelect.always) = 2 * time;
end M;
