model M
  discrete Real y;
equation
  when initial(1) then
    y = 1;
  end when;
end M;
