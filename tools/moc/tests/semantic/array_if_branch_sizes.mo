model M
  parameter Boolean c = true;
  Real x[2];
equation
  x = if c then {1, 2} else {1, 2, 3};
end M;
