model M
  Real x;
  discrete Real y;
equation
  x = time;
  when x then
    y = 1;
  end when;
end M;
