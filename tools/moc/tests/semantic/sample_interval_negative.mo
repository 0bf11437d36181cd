model M
  discrete Real y;
equation
  when sample(0, -0.1) then
    y = time;
  end when;
end M;
