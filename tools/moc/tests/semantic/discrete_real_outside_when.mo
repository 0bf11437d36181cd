model M
  discrete Real y;
equation
  y = time;
end M;
