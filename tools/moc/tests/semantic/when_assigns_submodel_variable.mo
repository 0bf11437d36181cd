model M
  model Sub
    discrete Real x;
  end Sub;
  Sub s;
equation
  when sample(0, 1) then
    s.x = 1;
  end when;
end M;
