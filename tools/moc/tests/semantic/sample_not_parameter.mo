model M
  Real x(start = 1);
  discrete Real y;
equation
  der(x) = 1;
  when sample(0, x) then
    y = time;
  end when;
end M;
